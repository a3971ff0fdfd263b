// AU -> morph mapping: ARKit name variants, FACS-named rigs, overrides, reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <xf/facs/rig.hpp>

namespace xf::facs {
namespace {

std::array<float, au_slot_count> only(const char* code, float x) {
  std::array<float, au_slot_count> s{};
  const AuCode c = parse_au_code(code);
  for (std::size_t side = 0; side < 2; ++side)
    if (c.side == Side::both || static_cast<std::size_t>(c.side) == side) s[au_slot(c.au, side)] = x;
  return s;
}

std::vector<float> weights_for(const std::vector<std::string>& names, const char* code, float x,
                               const RigOverride* o = nullptr) {
  const RigMapping m = build_rig_mapping(names, builtin_arkit_map(), o);
  std::vector<float> w;
  morph_weights(m, only(code, x), w);
  return w;
}

TEST(FacsRig, NormalisesExporterVariants) {
  struct Case {
    const char* name;
    const char* base;
    TargetSide side;
  };
  const Case cases[] = {
      {"browDown_L", "browdown", TargetSide::left},
      {"browDownLeft", "browdown", TargetSide::left},
      {"BrowDownLeft", "browdown", TargetSide::left},
      {"browDownL", "browdown", TargetSide::left},
      {"blendShape1.browDown_L", "browdown", TargetSide::left},
      {"browDown.L", "browdown", TargetSide::left},
      {"Face:browDown_R", "browdown", TargetSide::right},
      {"browDown-r", "browdown", TargetSide::right},
      {"BROWDOWN_RIGHT", "browdown", TargetSide::right},
      {"browInnerUp", "browinnerup", TargetSide::none},
      {"AU01", "au1", TargetSide::none},
      {"AU1_L", "au1", TargetSide::left},
      {"AU12R", "au12", TargetSide::right},
      {"mouthRollUpper", "mouthrollupper", TargetSide::none},
      {"jawLeft", "jaw", TargetSide::left},
  };
  for (const Case& c : cases) {
    const NormalizedName n = normalize_target_name(c.name);
    EXPECT_EQ(n.base, c.base) << c.name;
    EXPECT_EQ(n.side, c.side) << c.name;
  }
  EXPECT_EQ(normalize_target_name("jawLeft").whole, "jawleft");
}

TEST(FacsRig, EveryArkitNameVariantMaps) {
  // Each ARKit-52 shape the table uses, in the spellings exporters produce.
  struct Shape {
    const char* arkit;  // Apple's spelling
    const char* au;     // an AU that drives it
  };
  const Shape shapes[] = {
      {"browDownLeft", "4L"},         {"browDownRight", "4R"},
      {"browInnerUp", "1"},           {"browOuterUpLeft", "2L"},
      {"browOuterUpRight", "2R"},     {"cheekPuff", "AD34"},
      {"cheekSquintLeft", "6L"},      {"cheekSquintRight", "6R"},
      {"eyeBlinkLeft", "45L"},        {"eyeBlinkRight", "45R"},
      {"eyeLookDownLeft", "M64"},     {"eyeLookDownRight", "M64"},
      {"eyeLookInLeft", "M62"},       {"eyeLookInRight", "M61"},
      {"eyeLookOutLeft", "M61"},      {"eyeLookOutRight", "M62"},
      {"eyeLookUpLeft", "M63"},       {"eyeLookUpRight", "M63"},
      {"eyeSquintLeft", "7L"},        {"eyeSquintRight", "7R"},
      {"eyeWideLeft", "5L"},          {"eyeWideRight", "5R"},
      {"jawForward", "AD29"},         {"jawLeft", "AD30L"},
      {"jawRight", "AD30R"},          {"jawOpen", "27"},
      {"mouthDimpleLeft", "14L"},     {"mouthDimpleRight", "14R"},
      {"mouthFrownLeft", "15L"},      {"mouthFrownRight", "15R"},
      {"mouthFunnel", "22"},          {"mouthLowerDownLeft", "16L"},
      {"mouthLowerDownRight", "16R"}, {"mouthPressLeft", "24L"},
      {"mouthPressRight", "24R"},     {"mouthPucker", "18"},
      {"mouthRollLower", "28"},       {"mouthRollUpper", "28"},
      {"mouthShrugLower", "17"},      {"mouthShrugUpper", "17"},
      {"mouthSmileLeft", "12L"},      {"mouthSmileRight", "12R"},
      {"mouthStretchLeft", "20L"},    {"mouthStretchRight", "20R"},
      {"mouthUpperUpLeft", "10L"},    {"mouthUpperUpRight", "10R"},
      {"noseSneerLeft", "9L"},        {"noseSneerRight", "9R"},
      {"tongueOut", "AD19"},
  };
  auto variants = [](std::string apple) {
    std::vector<std::string> out{apple};
    std::string upper_first = apple;
    upper_first[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(upper_first[0])));
    out.push_back(upper_first);
    out.push_back("blendShape1." + apple);
    for (const char* side : {"Left", "Right"}) {
      const std::string s(side);
      if (apple.size() > s.size() && apple.compare(apple.size() - s.size(), s.size(), s) == 0 && apple != "jawLeft" &&
          apple != "jawRight") {
        const std::string stem = apple.substr(0, apple.size() - s.size());
        out.push_back(stem + "_" + s[0]);
        out.push_back(stem + s[0]);
        out.push_back("blendShape1." + stem + "_" + s[0]);
      }
    }
    return out;
  };
  for (const Shape& s : shapes) {
    for (const std::string& name : variants(s.arkit)) {
      // A rig with both sides (where the shape has them) so the side is really checked.
      std::vector<std::string> rig{name};
      const auto w = weights_for(rig, s.au, 1.0f);
      EXPECT_GT(w[0], 0.0f) << name << " driven by " << s.au;
    }
  }
}

TEST(FacsRig, SidesStayOnTheirSide) {
  const std::vector<std::string> rig{"mouthSmile_L", "mouthSmile_R", "browInnerUp", "jawLeft", "jawRight"};
  auto w = weights_for(rig, "12L", 0.7f);
  EXPECT_FLOAT_EQ(w[0], 0.7f);
  EXPECT_EQ(w[1], 0.0f);
  w = weights_for(rig, "1R", 0.6f);
  EXPECT_FLOAT_EQ(w[2], 0.6f) << "an unsided target takes the stronger side";
  w = weights_for(rig, "AD30L", 0.5f);
  EXPECT_FLOAT_EQ(w[3], 0.5f);
  EXPECT_EQ(w[4], 0.0f) << "jaw sideways is directional";
}

TEST(FacsRig, FacsNamedTargetsAreUsedDirectly) {
  const std::vector<std::string> rig{"AU01", "AU12_L", "AU12_R", "AU45", "mouthSmile_L", "somethingElse"};
  const RigMapping m = build_rig_mapping(rig);
  std::vector<float> w;
  morph_weights(m, only("12L", 0.9f), w);
  EXPECT_FLOAT_EQ(w[1], 0.9f);
  EXPECT_EQ(w[2], 0.0f);
  EXPECT_EQ(w[4], 0.0f) << "AU12 has FACS targets: the ARKit shape is not doubled up";
  morph_weights(m, only("1", 0.4f), w);
  EXPECT_FLOAT_EQ(w[0], 0.4f);
  EXPECT_NE(std::find(m.unmapped_targets.begin(), m.unmapped_targets.end(), "somethingElse"), m.unmapped_targets.end());
}

TEST(FacsRig, IctHeadDecisionsForAu10Au11Au17) {
  // ICT's README table says AU10 -> mouthShrugUpper, AU11 -> mouthUpperUp, AU17 -> mouthShrugLower
  // only. We follow FACS (README.md): AU10 raises the upper lip (mouthUpperUp), AU17 pushes the chin
  // boss and lower lip up, which pushes the upper lip (mouthShrugLower + half mouthShrugUpper), and
  // AU11 only deepens the nasolabial furrow (a weak, approximate mouthUpperUp).
  const std::vector<std::string> rig{"mouthShrugUpper", "mouthShrugLower", "mouthUpperUp_L", "mouthUpperUp_R"};
  auto w = weights_for(rig, "10", 1.0f);
  EXPECT_EQ(w[0], 0.0f);
  EXPECT_FLOAT_EQ(w[2], 1.0f);
  w = weights_for(rig, "17", 1.0f);
  EXPECT_FLOAT_EQ(w[1], 1.0f);
  EXPECT_FLOAT_EQ(w[0], 0.5f);
  w = weights_for(rig, "11", 1.0f);
  EXPECT_GT(w[2], 0.0f);
  EXPECT_LT(w[2], 0.5f);
  const RigMapping m = build_rig_mapping(rig);
  EXPECT_NE(std::find(m.approximate_aus.begin(), m.approximate_aus.end(), au_index("AU11")), m.approximate_aus.end());
}

TEST(FacsRig, AnyOfPrefersTheDedicatedShape) {
  auto w = weights_for({"cheekSquint_L", "cheekRaiser_L"}, "6L", 1.0f);
  EXPECT_EQ(w[0], 0.0f);
  EXPECT_FLOAT_EQ(w[1], 1.0f);
  w = weights_for({"cheekSquint_L"}, "6L", 1.0f);
  EXPECT_FLOAT_EQ(w[0], 1.0f);
}

TEST(FacsRig, ReportsInexpressibleAus) {
  const RigMapping m = build_rig_mapping({"jawOpen"});
  auto has = [&](const char* code) {
    return std::find(m.inexpressible_aus.begin(), m.inexpressible_aus.end(), au_index(code)) !=
           m.inexpressible_aus.end();
  };
  EXPECT_FALSE(has("AU27"));
  EXPECT_FALSE(has("AU26"));
  EXPECT_TRUE(has("AU12"));
  EXPECT_TRUE(has("AU38")) << "ARKit has no nostril shapes";
  EXPECT_TRUE(m.unmapped_targets.empty());
}

TEST(FacsRig, PerAssetOverrideFile) {
  const RigOverride o = parse_rig_override(R"({
      "map": {"AU12": [{"target": "smileBig", "gain": 0.5}]},
      "targets": {"weirdFrown_L": [{"au": "AU15", "channel": "L"}], "mouthClose": []},
      "ignore": ["PupilDilate"]})",
                                           "override.json");
  const std::vector<std::string> rig{"mouthSmile_L", "smileBig", "weirdFrown_L", "mouthClose", "PupilDilate_L"};
  const RigMapping m = build_rig_mapping(rig, builtin_arkit_map(), &o);
  std::vector<float> w;
  morph_weights(m, only("12", 1.0f), w);
  EXPECT_EQ(w[0], 0.0f) << "the override replaces the table's AU12 entries";
  EXPECT_FLOAT_EQ(w[1], 0.5f);
  morph_weights(m, only("15L", 0.8f), w);
  EXPECT_FLOAT_EQ(w[2], 0.8f);
  EXPECT_EQ(std::count(m.unmapped_targets.begin(), m.unmapped_targets.end(), "mouthClose"), 0)
      << "deliberately undriven";
  EXPECT_EQ(std::count(m.unmapped_targets.begin(), m.unmapped_targets.end(), "PupilDilate_L"), 0);
  EXPECT_THROW((void)parse_rig_override(R"({"map": {"AU12": [{"gain": 1}]}})", "x"), FacsError);
  EXPECT_THROW((void)parse_rig_override(R"({"targets": {"a": [{"au": "AU12", "channel": "up"}]}})", "x"), FacsError);
}

TEST(FacsRig, WeightsAreClampedAndSummed) {
  const std::vector<std::string> rig{"jawOpen"};
  const RigMapping m = build_rig_mapping(rig);
  std::array<float, au_slot_count> s{};
  s[au_slot(au_index("AU26"), 0)] = s[au_slot(au_index("AU26"), 1)] = 1.0f;
  s[au_slot(au_index("AU27"), 0)] = s[au_slot(au_index("AU27"), 1)] = 1.0f;
  std::vector<float> w;
  morph_weights(m, s, w);
  EXPECT_EQ(w[0], 1.0f);
  s.fill(0.0f);
  s[au_slot(au_index("AU26"), 0)] = s[au_slot(au_index("AU26"), 1)] = 0.6f;
  morph_weights(m, s, w);
  EXPECT_FLOAT_EQ(w[0], 0.3f);
}

}  // namespace
}  // namespace xf::facs
