// The AU catalogue and FACS notation.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include <xf/facs/catalogue.hpp>

namespace xf::facs {
namespace {

TEST(FacsCatalogue, HasEveryMainActionUnitAndTheRigCodes) {
  const unsigned main_aus[] = {1,  2,  4,  5,  6,  7,  9,  10, 11, 12, 13, 14, 15, 16, 17, 18,
                               20, 22, 23, 24, 25, 26, 27, 28, 38, 39, 41, 42, 43, 44, 45, 46};
  for (unsigned n : main_aus) EXPECT_TRUE(find_au(CodeKind::au, n).has_value()) << "AU" << n;
  for (unsigned n : {19u, 29u, 30u, 33u, 34u}) EXPECT_TRUE(find_au(CodeKind::ad, n).has_value()) << "AD" << n;
  for (unsigned n : {61u, 62u, 63u, 64u}) EXPECT_TRUE(find_au(CodeKind::eye, n).has_value()) << "M" << n;
  std::set<std::string> labels;
  for (std::size_t i = 0; i < au_count; ++i) labels.insert(au_label(i));
  EXPECT_EQ(labels.size(), au_count) << "labels are unique";
}

TEST(FacsCatalogue, NamesFollowFacsNotTheSeedSlips) {
  EXPECT_EQ(catalogue()[au_index("AU4")].name, "Brow Lowerer");
  EXPECT_EQ(catalogue()[au_index("AU12")].name, "Lip Corner Puller");
  EXPECT_EQ(catalogue()[au_index("AU6")].name, "Cheek Raiser");
  EXPECT_EQ(catalogue()[au_index("AU17")].name, "Chin Raiser");
  EXPECT_EQ(catalogue()[au_index("AU10")].name, "Upper Lip Raiser");
  EXPECT_EQ(catalogue()[au_index("AU11")].name, "Nasolabial Deepener");
  EXPECT_EQ(catalogue()[au_index("AU9")].name, "Nose Wrinkler");
}

TEST(FacsCatalogue, OnsetsAreHumanAndOffsetsNoFasterThanOnsets) {
  for (const AuInfo& a : catalogue()) {
    EXPECT_GE(a.onset_s, 0.08f) << a.name;
    EXPECT_LE(a.onset_s, 0.5f) << a.name;
    EXPECT_GE(a.offset_s, a.onset_s) << a.name;
  }
}

TEST(FacsNotation, ParsesTheVariantsGamesAndCodersWrite) {
  const std::size_t au12 = au_index("AU12");
  for (const char* s : {"12", "AU12", "au12", "AU012", " 12 "}) {
    const AuCode c = parse_au_code(s);
    EXPECT_EQ(c.au, au12) << s;
    EXPECT_EQ(c.side, Side::both) << s;
    EXPECT_FALSE(c.intensity.has_value()) << s;
  }
  for (const char* s : {"12R", "R12", "AU12R", "AU12_R", "r12"}) {
    const AuCode c = parse_au_code(s);
    EXPECT_EQ(c.au, au12) << s;
    EXPECT_EQ(c.side, Side::right) << s;
  }
  EXPECT_EQ(parse_au_code("L1").side, Side::left);
  EXPECT_EQ(parse_au_code("AU1_L").side, Side::left);
  const AuCode c = parse_au_code("R12C");
  EXPECT_EQ(c.side, Side::right);
  ASSERT_TRUE(c.intensity.has_value());
  EXPECT_FLOAT_EQ(*c.intensity, 0.6f);
  EXPECT_EQ(parse_au_code("12B").intensity.value(), letter_intensity('B'));  // B is an intensity, not a side
  EXPECT_EQ(catalogue()[parse_au_code("AD19").au].name, "Tongue Show");
  EXPECT_EQ(catalogue()[parse_au_code("M61").au].name, "Eyes Turn Left");
  EXPECT_EQ(parse_au_code("30L").side, Side::left);
}

TEST(FacsNotation, RejectsBadCodesWithAClearMessage) {
  for (const char* s : {"", "AU", "AU3", "AU99", "12X", "AU12RR", "abc", "AU-"}) {
    try {
      (void)parse_au_code(s);
      ADD_FAILURE() << "accepted '" << s << "'";
    } catch (const FacsError& e) {
      EXPECT_NE(std::string(e.what()).find("FACS code"), std::string::npos) << e.what();
    }
  }
}

TEST(FacsNotation, IntensityLettersRoundTrip) {
  const char letters[] = {'A', 'B', 'C', 'D', 'E'};
  float last = 0.0f;
  for (char l : letters) {
    const float x = letter_intensity(l);
    EXPECT_GT(x, last);
    EXPECT_EQ(intensity_letter(x), l);
    EXPECT_EQ(letter_intensity(static_cast<char>(l - 'A' + 'a')), x);
    last = x;
  }
  EXPECT_FLOAT_EQ(letter_intensity('E'), 1.0f);
  EXPECT_EQ(intensity_letter(0.0f), '0');
  EXPECT_THROW((void)letter_intensity('F'), FacsError);
}

TEST(FacsNotation, AuSettingsFromTheCommandLine) {
  const AuSetting s = parse_au_setting("12R:0.8");
  EXPECT_EQ(s.code.au, au_index("12"));
  EXPECT_EQ(s.code.side, Side::right);
  EXPECT_FLOAT_EQ(s.intensity, 0.8f);
  EXPECT_FLOAT_EQ(parse_au_setting("AU4:D").intensity, 0.8f);
  for (const char* bad : {"12R", "12R:", "12R:1.5", "12R:-0.1", "12R:nan", "12R:0.5x", "99:0.5"})
    EXPECT_THROW((void)parse_au_setting(bad), FacsError) << bad;
}

}  // namespace
}  // namespace xf::facs
