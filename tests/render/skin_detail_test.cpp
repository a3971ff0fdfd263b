// The renderer's skin detail without a GL context: the wet film's slope that tilts the water over
// a trail's edges (SkinDetail::film_slope, internal to xf::render).
#include <gtest/gtest.h>

#include <vector>

#include "../../modules/render/src/skin_detail.hpp"

namespace xf::render {
namespace {

constexpr int side = 11;           // vertices per row
constexpr float spacing = 0.003f;  // 3 mm, as on the ICT face

// A flat square of skin in the xy plane, two triangles per cell, every vertex its own weld group.
struct FlatSkin {
  FaceMesh mesh;
  FacePaint paint;
  FlatSkin() {
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) mesh.rest_positions.emplace_back(float(x) * spacing, float(y) * spacing, 0.0f);
    mesh.rest_normals.assign(mesh.rest_positions.size(), glm::vec3(0.0f, 0.0f, 1.0f));
    for (std::uint32_t y = 0; y + 1 < side; ++y)
      for (std::uint32_t x = 0; x + 1 < side; ++x) {
        const std::uint32_t a = y * side + x, b = a + 1, c = a + side, d = c + 1;
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({a, d, c});
      }
    paint.triangle_kinds.assign(mesh.triangles.size(), SurfaceKind::skin);
    paint.vertex_kinds.assign(mesh.rest_positions.size(), SurfaceKind::skin);
    paint.region.assign(mesh.rest_positions.size(), 0.0f);
  }
  [[nodiscard]] std::vector<float> wetness(auto of_column) const {
    std::vector<float> w;
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) w.push_back(of_column(x));
    return w;
  }
};

TEST(FilmSlope, ARampHasItsGradientAtEveryVertex) {
  FlatSkin skin;
  SkinDetail detail(skin.mesh, skin.paint);
  const auto slope = detail.film_slope(skin.wetness([](int x) { return 0.1f * float(x); }));
  ASSERT_EQ(slope.size(), skin.mesh.rest_positions.size());
  for (const glm::vec3& g : slope) {
    EXPECT_NEAR(g.x, 0.1f / spacing, 1e-2f);  // 33.3 per metre
    EXPECT_NEAR(g.y, 0.0f, 1e-2f);
    EXPECT_NEAR(g.z, 0.0f, 1e-6f);
  }
}

// A trail down column 5: the film rises towards it from both sides, so the slope points inwards
// on its left and right, is zero on its crest, and the dry skin far from it is flat.
TEST(FilmSlope, ATrailsEdgesSlopeTowardsItAndDrySkinIsFlat) {
  FlatSkin skin;
  SkinDetail detail(skin.mesh, skin.paint);
  const auto slope = detail.film_slope(skin.wetness([](int x) { return x == 5 ? 1.0f : 0.0f; }));
  const auto at = [&](int x, int y) { return slope[static_cast<std::size_t>(y * side + x)]; };
  EXPECT_GT(at(4, 5).x, 0.1f / spacing);
  EXPECT_LT(at(6, 5).x, -0.1f / spacing);
  EXPECT_NEAR(at(4, 5).x, -at(6, 5).x, 1e-3f / spacing);
  EXPECT_NEAR(at(5, 5).x, 0.0f, 1e-3f / spacing);
  EXPECT_EQ(at(1, 5), glm::vec3(0.0f));
  EXPECT_EQ(at(9, 5), glm::vec3(0.0f));
}

TEST(FilmSlope, DryOrMismatchedWetnessGivesAFlatFilm) {
  FlatSkin skin;
  SkinDetail detail(skin.mesh, skin.paint);
  for (const glm::vec3& g : detail.film_slope(skin.wetness([](int) { return 0.0f; }))) EXPECT_EQ(g, glm::vec3(0.0f));
  const std::vector<float> short_list(5, 1.0f);
  for (const glm::vec3& g : detail.film_slope(short_list)) EXPECT_EQ(g, glm::vec3(0.0f));
}

}  // namespace
}  // namespace xf::render
