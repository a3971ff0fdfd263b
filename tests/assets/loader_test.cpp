#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include <xf/assets/loader.hpp>

namespace {
const std::string assets = XF_TEST_ASSETS_DIR;
const std::string ict = assets + "/ict-facekit/ICTFaceModel_57targets_sparse.glb";

const xf::FaceMesh& ict_face() {
  static const xf::LoadResult r = xf::load_face(ict);
  if (!r.face) throw std::runtime_error(r.error->code + ": " + r.error->message + " at " + r.error->json_pointer);
  return *r.face;
}

TEST(Loader, IctHeadCounts) {
  const xf::FaceMesh& f = ict_face();
  EXPECT_EQ(f.rest_positions.size(), 28911u);
  EXPECT_EQ(f.rest_normals.size(), 28911u);
  EXPECT_EQ(f.uvs.size(), 28911u);
  EXPECT_EQ(f.morph_targets.size(), 57u);
  EXPECT_EQ(f.primitives.size(), 12u);
  EXPECT_EQ(f.landmarks.size(), 68u);
  EXPECT_EQ(f.morph_targets[0].name, "browDown_L");
  EXPECT_EQ(f.triangle_materials.size(), f.triangles.size());
  EXPECT_EQ(f.topology.triangle_neighbours.size(), f.triangles.size());
  EXPECT_EQ(f.topology.vertex_triangle_offsets.size(), f.rest_positions.size() + 1);
}

TEST(Loader, IctSparseTargetsApplyExactly) {
  const xf::FaceMesh& f = ict_face();
  std::vector<glm::vec3> pos;
  xf::apply_morph_targets(f, std::vector<float>(f.morph_targets.size(), 0.0f), pos);
  ASSERT_EQ(pos.size(), f.rest_positions.size());
  EXPECT_EQ(0, std::memcmp(pos.data(), f.rest_positions.data(), pos.size() * sizeof(glm::vec3)));
  const auto jaw = f.find_morph_target("jawOpen");
  ASSERT_TRUE(jaw);
  std::vector<float> w(f.morph_targets.size(), 0.0f);
  w[*jaw] = 1.0f;
  xf::apply_morph_targets(f, w, pos);
  const std::uint32_t chin = f.landmarks[8];
  EXPECT_LT(pos[chin].y - f.rest_positions[chin].y, -0.01f);
  for (const xf::MorphTarget& t : f.morph_targets) EXPECT_FALSE(t.vertices.empty()) << t.name;
}
}  // namespace

// A head whose height fits no unit (the Lee Perry-Smith scan stands 7.9 units tall) is scaled to a
// human head from its anatomy, with a warning naming the rule; a head in metres keeps scale 1.
TEST(Loader, AHeadInNoUnitIsScaledFromItsAnatomy) {
  const auto lps = xf::load_face(std::string(XF_TEST_ASSETS_DIR) + "/leeperrysmith/LeePerrySmith.glb");
  ASSERT_TRUE(lps.face) << (lps.error ? lps.error->message : "");
  const float height = lps.face->bounds_max.y - lps.face->bounds_min.y;
  EXPECT_GE(height, 0.18f);
  EXPECT_LE(height, 0.30f);
  EXPECT_EQ(lps.scene.scale_rule, "head height") << "the scan has no eye meshes";
  EXPECT_NEAR(lps.scene.scale, 0.23 / 7.945, 1e-3);
  const bool warned = std::any_of(lps.warnings.begin(), lps.warnings.end(), [](const std::string& w) {
    return w.find("scaled by") != std::string::npos && w.find("head height") != std::string::npos;
  });
  EXPECT_TRUE(warned);
  const auto ict = xf::load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
  ASSERT_TRUE(ict.face);
  EXPECT_EQ(ict.scene.scale, 1.0);
  EXPECT_EQ(ict.scene.scale_rule, "unit");
  // The caller's unit wins over anatomy.
  xf::LoadOptions metres;
  metres.units = xf::Units::metres;
  const auto kept = xf::load_face(std::string(XF_TEST_ASSETS_DIR) + "/leeperrysmith/LeePerrySmith.glb", metres);
  ASSERT_TRUE(kept.face);
  EXPECT_EQ(kept.scene.scale_rule, "caller");
  EXPECT_GT(kept.face->bounds_max.y - kept.face->bounds_min.y, 7.0f);
}
