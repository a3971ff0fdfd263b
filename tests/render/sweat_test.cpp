#include <gtest/gtest.h>

#include <cmath>

#include <xf/render/materials.hpp>
#include <xf/render/sweat_texture.hpp>

namespace xf::render {
namespace {

FaceFrame frame() {
  FaceFrame f;
  f.centre = {0.0f, 0.0f, 0.08f};
  f.brow_y = 0.03f;
  f.hairline_y = 0.09f;
  f.forehead_half_width = 0.05f;
  return f;
}

TEST(SweatNormalMap, IsDeterministicTileableAndHasBeads) {
  const SweatNormalMap a = make_sweat_normal_map(128, 3u, 120);
  const SweatNormalMap b = make_sweat_normal_map(128, 3u, 120);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_NE(a.rgba, make_sweat_normal_map(128, 4u, 120).rgba);
  std::size_t covered = 0, tilted = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    if (a.rgba[i + 3] > 0) ++covered;
    if (std::abs(int{a.rgba[i]} - 128) > 10) ++tilted;
    EXPECT_GE(a.rgba[i + 2], 128);  // normals point out of the skin
  }
  EXPECT_GT(covered, a.rgba.size() / 4 / 20);  // at least 5% of the tile
  EXPECT_LT(covered, a.rgba.size() / 4);       // dry skin between beads
  EXPECT_GT(tilted, 0u);
}

TEST(SweatDecals, NoneWithoutRateOrBeforeStart) {
  TextureSweat s;
  s.time_s = 10.0;
  EXPECT_TRUE(sweat_decals(s, frame()).empty());
  s.drops_per_second = 2.0f;
  s.time_s = 0.0;
  EXPECT_TRUE(sweat_decals(s, frame()).empty());
  s.time_s = std::nan("");
  EXPECT_TRUE(sweat_decals(s, frame()).empty());
}

TEST(SweatDecals, SlideDownTheForeheadOverTime) {
  TextureSweat s;
  s.drops_per_second = 1.0f;
  s.time_s = 0.5;
  const auto early = sweat_decals(s, frame());
  ASSERT_EQ(early.size(), 1u);
  s.time_s = 1.4;
  const auto later = sweat_decals(s, frame());
  ASSERT_GE(later.size(), 2u);
  // Drop 0 is the first (oldest) in both lists: it moved down, its trail stays above it.
  EXPECT_LT(later[0].head.y, early[0].head.y);
  EXPECT_GT(later[0].tail.y, later[0].head.y);
  EXPECT_EQ(later[0].head.x, early[0].head.x);
  for (const SweatDecal& d : later) {
    EXPECT_GE(d.head.y, frame().brow_y - 0.003f);
    EXPECT_LE(d.head.y, frame().hairline_y);
  }
  // Deterministic.
  const auto again = sweat_decals(s, frame());
  ASSERT_EQ(again.size(), later.size());
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].head, later[i].head);
}

TEST(SweatDecals, BoundedAndSidePatternKeepsTheMiddleDry) {
  TextureSweat s;
  s.drops_per_second = 40.0f;
  s.time_s = 30.0;
  s.pattern = SweatPattern::sides;
  const auto decals = sweat_decals(s, frame());
  EXPECT_EQ(static_cast<int>(decals.size()), max_sweat_decals);
  for (const SweatDecal& d : decals) EXPECT_GE(std::abs(d.head.x) / frame().forehead_half_width, 0.349f);
  EXPECT_EQ(sweat_pattern_middle_weight(SweatPattern::sides), 0.0f);
  EXPECT_GT(sweat_pattern_middle_weight(SweatPattern::forehead),
            sweat_pattern_middle_weight(SweatPattern::sides_middle));
}

TEST(Materials, KindsFromNamesAndClasses) {
  EXPECT_EQ(surface_kind_for(MaterialClass::eye, "M_IrisLeft"), SurfaceKind::iris);
  EXPECT_EQ(surface_kind_for(MaterialClass::eye, "M_ScleraRight"), SurfaceKind::sclera);
  EXPECT_EQ(surface_kind_for(MaterialClass::other, "M_EyeOcclusion"), SurfaceKind::hidden);
  EXPECT_EQ(surface_kind_for(MaterialClass::other, "M_GumsTongue"), SurfaceKind::mouth);
  EXPECT_EQ(surface_kind_for(MaterialClass::lacrimal_fluid, "M_LacrimalFluid"), SurfaceKind::tear_film);
  EXPECT_EQ(surface_kind_for(MaterialClass::skin, "M_Face"), SurfaceKind::skin);
  // Oil smooths and strengthens the skin's specular lobe.
  EXPECT_LT(skin_specular(1.0f).roughness, skin_specular(0.0f).roughness);
  EXPECT_GT(skin_specular(1.0f).scale, skin_specular(0.0f).scale);
  EXPECT_EQ(skin_specular(5.0f).roughness, skin_specular(1.0f).roughness);
}

}  // namespace
}  // namespace xf::render
