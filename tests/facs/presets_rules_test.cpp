// Presets (seed Table 3, EMFACS), emotion blending, combination rules.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include <xf/facs/presets.hpp>
#include <xf/facs/rules.hpp>

namespace xf::facs {
namespace {

std::set<std::string> au_set(const PresetFamily& f, EmotionKind k) {
  std::set<std::string> out;
  for (const PresetAu& p : f.emotions[static_cast<std::size_t>(k)]) {
    std::string label = au_label(p.au);
    if (p.side == Side::left) label = "L" + label;
    if (p.side == Side::right) label = "R" + label;
    out.insert(label);
  }
  return out;
}

TEST(FacsPresets, SeedFamilyIsTable3OfSeedPaper000) {
  const PresetFamily* seed = builtin_presets().find("seed");
  ASSERT_NE(seed, nullptr);
  using S = std::set<std::string>;
  EXPECT_EQ(au_set(*seed, EmotionKind::anger), (S{"AU26", "AU4", "AU17", "AU10", "AU9", "AU20", "AU2"}));
  EXPECT_EQ(au_set(*seed, EmotionKind::fear), (S{"AU2", "AU4", "AU5", "AU26", "AU15", "AU20", "AU1"}));
  EXPECT_EQ(au_set(*seed, EmotionKind::happiness), (S{"AU14", "AU12", "AU6", "AU1"}));
  EXPECT_EQ(au_set(*seed, EmotionKind::sadness), (S{"AU23", "AU1", "AU15", "AU4"}));
  EXPECT_FALSE(seed->defined[static_cast<std::size_t>(EmotionKind::surprise)]);
}

TEST(FacsPresets, EmfacsPrototypes) {
  const PresetFamily* em = builtin_presets().find("emfacs");
  ASSERT_NE(em, nullptr);
  using S = std::set<std::string>;
  EXPECT_EQ(au_set(*em, EmotionKind::happiness), (S{"AU6", "AU12"}));
  EXPECT_EQ(au_set(*em, EmotionKind::sadness), (S{"AU1", "AU4", "AU15"}));
  EXPECT_EQ(au_set(*em, EmotionKind::surprise), (S{"AU1", "AU2", "AU5", "AU26"}));
  EXPECT_EQ(au_set(*em, EmotionKind::fear), (S{"AU1", "AU2", "AU4", "AU5", "AU7", "AU20", "AU26"}));
  EXPECT_EQ(au_set(*em, EmotionKind::anger), (S{"AU4", "AU5", "AU7", "AU23"}));
  EXPECT_EQ(au_set(*em, EmotionKind::disgust), (S{"AU9", "AU15", "AU16"}));
  EXPECT_EQ(au_set(*em, EmotionKind::contempt), (S{"RAU12", "RAU14"}));  // unilateral
  // Surprise's 5B is a slight lid raise.
  for (const PresetAu& p : em->emotions[static_cast<std::size_t>(EmotionKind::surprise)])
    if (p.au == au_index("AU5")) {
      EXPECT_FLOAT_EQ(p.intensity, letter_intensity('B'));
    }
}

TEST(FacsPresets, EmotionTargetsScaleAndBlendWithoutPassingOne) {
  const PresetFamily& em = *builtin_presets().find("emfacs");
  std::array<float, au_slot_count> t{};
  Emotion e;
  e[EmotionKind::happiness] = 0.5f;
  emotion_targets(em, e, 1.0f, t);
  const std::size_t au12 = au_index("AU12"), au1 = au_index("AU1");
  EXPECT_FLOAT_EQ(t[au_slot(au12, 0)], 0.5f);
  EXPECT_FLOAT_EQ(t[au_slot(au12, 1)], 0.5f);
  EXPECT_FLOAT_EQ(t[au_slot(au1, 0)], 0.0f);
  // Fear and surprise both raise AU1 fully: the blend reinforces but stays <= 1.
  Emotion both;
  both[EmotionKind::fear] = 0.6f;
  both[EmotionKind::surprise] = 0.6f;
  emotion_targets(em, both, 1.0f, t);
  EXPECT_GT(t[au_slot(au1, 0)], 0.6f);
  EXPECT_LE(t[au_slot(au1, 0)], 1.0f);
  EXPECT_FLOAT_EQ(t[au_slot(au1, 0)], 1.0f - 0.4f * 0.4f);
  // Contempt is one-sided.
  Emotion c;
  c[EmotionKind::contempt] = 1.0f;
  emotion_targets(em, c, 1.0f, t);
  EXPECT_EQ(t[au_slot(au12, 0)], 0.0f);
  EXPECT_GT(t[au_slot(au12, 1)], 0.0f);
  // NaN and out-of-range intensities never get in.
  Emotion bad;
  bad[EmotionKind::anger] = std::numeric_limits<float>::quiet_NaN();
  bad[EmotionKind::fear] = 7.0f;
  emotion_targets(em, bad, 1.0f, t);
  for (float x : t) {
    EXPECT_TRUE(x >= 0.0f && x <= 1.0f);
  }
}

TEST(FacsPresets, AGameOverridesAndAddsFamilies) {
  PresetLibrary lib = builtin_presets();
  lib.merge(parse_presets(R"({"families": {
      "seed": {"emotions": {"happiness": {"AU12": 0.5}}},
      "mine": {"source": "test", "emotions": {"embarrassment": {"AU12": "B", "M64": 0.6}}}}})",
                          "test"));
  const PresetFamily* seed = lib.find("seed");
  ASSERT_NE(seed, nullptr);
  EXPECT_EQ(au_set(*seed, EmotionKind::happiness), (std::set<std::string>{"AU12"}));
  EXPECT_EQ(au_set(*seed, EmotionKind::anger).size(), 7u) << "emotions not named are kept";
  ASSERT_NE(lib.find("mine"), nullptr);
  EXPECT_EQ(au_set(*lib.find("mine"), EmotionKind::embarrassment), (std::set<std::string>{"AU12", "M64"}));
}

TEST(FacsPresets, BadDocumentsSayWhereTheyAreWrong) {
  auto message = [](const char* json) {
    try {
      (void)parse_presets(json, "doc.json");
    } catch (const FacsError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("{").find("invalid JSON"), std::string::npos);
  EXPECT_NE(message(R"({"x": 1})").find("missing \"families\""), std::string::npos);
  EXPECT_NE(message(R"({"families": {"f": {"emotions": {"glee": {}}}}})").find("/families/f/emotions/glee"),
            std::string::npos);
  EXPECT_NE(message(R"({"families": {"f": {"emotions": {"fear": {"AU99": 1}}}}})").find("AU99"), std::string::npos);
  EXPECT_NE(message(R"({"families": {"f": {"emotions": {"fear": {"AU1": 2}}}}})").find("/families/f/emotions/fear/AU1"),
            std::string::npos);
  EXPECT_NE(message(R"({"families": {"f": {"emotions": {"fear": {"AU1": "Q"}}}}})").find("A-E"), std::string::npos);
}

// --- rules ---------------------------------------------------------------------------------------

std::array<float, au_slot_count> slots_with(std::initializer_list<std::pair<const char*, float>> values) {
  std::array<float, au_slot_count> s{};
  for (const auto& [code, x] : values) {
    const AuCode c = parse_au_code(code);
    for (std::size_t side = 0; side < 2; ++side)
      if (c.side == Side::both || static_cast<std::size_t>(c.side) == side) s[au_slot(c.au, side)] = x;
  }
  return s;
}
float at(const std::array<float, au_slot_count>& s, const char* code) {
  const AuCode c = parse_au_code(code);
  return s[au_slot(c.au, c.side == Side::right ? 1 : 0)];
}

TEST(FacsRules, LipCornerPullerAndDepressorShareOneSide) {
  auto s = slots_with({{"12L", 0.9f}, {"15L", 0.7f}, {"12R", 0.2f}, {"15R", 1.0f}});
  apply_output_rules(builtin_rules(), s);
  EXPECT_FLOAT_EQ(at(s, "12L"), 0.9f) << "the stronger keeps its value";
  EXPECT_NEAR(at(s, "15L"), 0.1f, 1e-6f);
  EXPECT_FLOAT_EQ(at(s, "15R"), 1.0f);
  EXPECT_FLOAT_EQ(at(s, "12R"), 0.0f);
}

TEST(FacsRules, JawChainLetsTheBiggerOpeningLead) {
  auto s = slots_with({{"25", 1.0f}, {"26", 0.7f}, {"27", 0.2f}});
  apply_output_rules(builtin_rules(), s);
  EXPECT_FLOAT_EQ(at(s, "27"), 0.2f);
  EXPECT_FLOAT_EQ(at(s, "26"), 0.7f);
  EXPECT_NEAR(at(s, "25"), 0.1f, 1e-6f);
  auto full = slots_with({{"25", 1.0f}, {"26", 1.0f}, {"27", 1.0f}});
  apply_output_rules(builtin_rules(), full);
  EXPECT_FLOAT_EQ(at(full, "27"), 1.0f);
  EXPECT_FLOAT_EQ(at(full, "26"), 0.0f);
  EXPECT_FLOAT_EQ(at(full, "25"), 0.0f);
}

TEST(FacsRules, AStrongSmileBringsTheCheekRaiser) {
  auto weak = slots_with({{"12", 0.5f}});
  apply_target_rules(builtin_rules(), weak);
  EXPECT_EQ(at(weak, "6"), 0.0f);
  auto strong = slots_with({{"12", 1.0f}});
  apply_target_rules(builtin_rules(), strong);
  EXPECT_FLOAT_EQ(at(strong, "6"), 0.7f);
  auto already = slots_with({{"12", 1.0f}, {"6", 0.9f}});
  apply_target_rules(builtin_rules(), already);
  EXPECT_FLOAT_EQ(at(already, "6"), 0.9f) << "coactivation only raises";
  auto out = slots_with({{"12", 1.0f}});
  apply_output_rules(builtin_rules(), out);
  EXPECT_EQ(at(out, "6"), 0.0f) << "not applied to final intensities";
}

TEST(FacsRules, ClampsAndCustomRuleSets) {
  const RuleSet r = parse_rules(R"({"rules": [{"type": "clamp", "au": "AU20", "max": 0.5},
                                               {"type": "exclusive", "aus": ["AU1", "AU4"], "budget": 1.2}]})",
                                "custom");
  auto s = slots_with({{"20", 0.9f}, {"1", 1.0f}, {"4", 0.8f}});
  apply_output_rules(r, s);
  EXPECT_FLOAT_EQ(at(s, "20"), 0.5f);
  EXPECT_FLOAT_EQ(at(s, "1"), 1.0f);
  EXPECT_NEAR(at(s, "4"), 0.2f, 1e-6f);
  EXPECT_THROW((void)parse_rules(R"({"rules": [{"type": "merge", "aus": ["AU1", "AU2"]}]})", "x"), FacsError);
  EXPECT_THROW((void)parse_rules(R"({"rules": [{"type": "exclusive", "aus": ["AU1"]}]})", "x"), FacsError);
  EXPECT_THROW((void)parse_rules(R"({"rules": [{"type": "clamp", "au": "12R", "max": 0.5}]})", "x"), FacsError);
  EXPECT_THROW((void)parse_rules(R"({"rules": [], "blink": {"rate_per_min": 100, "min_interval_s": 2}})", "x"),
               FacsError);
}

TEST(FacsRules, BuiltinBlinkIsHuman) {
  const BlinkParams& b = builtin_rules().blink;
  EXPECT_GE(b.rate_per_min, 10.0f);
  EXPECT_LE(b.rate_per_min, 25.0f);
  EXPECT_NEAR(b.shape.close_s, 0.1f, 0.05f);
  ASSERT_FALSE(b.suppress_when.empty());
  EXPECT_EQ(b.suppress_when[0].first, au_index("AU5"));
}

}  // namespace
}  // namespace xf::facs
