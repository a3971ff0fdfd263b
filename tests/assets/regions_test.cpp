#include <gtest/gtest.h>

#include <xf/assets/loader.hpp>
#include <xf/assets/regions.hpp>

namespace {
const std::string ict = std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb";

TEST(Regions, LandmarksAndAutomaticAgreeOnIct) {
  const xf::LoadResult r = xf::load_face(ict);
  ASSERT_TRUE(r.face);
  const auto lm = xf::derive_regions(*r.face, xf::RegionSource::landmarks);
  std::vector<std::string> warnings;
  const auto au = xf::derive_regions(*r.face, xf::RegionSource::automatic, &warnings);
  for (auto& w : warnings) ADD_FAILURE() << w;
  for (const auto& a : lm) {
    const xf::FaceRegion* b = nullptr;
    for (const auto& x : au) if (x.name == a.name) b = &x;
    ASSERT_NE(b, nullptr) << a.name;
    const auto g = xf::region_agreement(a, *b);
    printf("%-24s lm %5zu au %5zu  lm-core-in-au %.2f au-core-in-lm %.2f\n", a.name.c_str(), a.vertices.size(), b->vertices.size(), g.a_core_in_b, g.b_core_in_a);
    EXPECT_GE(g.worst(), 0.8) << a.name;
  }
}
}  // namespace
