// Expressions on the real ICT head: the face moves the way FACS says each emotion moves it.
#include <gtest/gtest.h>
#include <components/face.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include <xf/facs/expression.hpp>

#include "ict.hpp"

namespace xf::facs {
namespace {

// Multi-PIE 68-point indices (0-based): brows 17-26 (inner ends 21, 22), lower lids 40/41 and 46/47,
// mouth corners 48 and 54.
constexpr std::size_t kBrows[] = {17, 18, 19, 20, 21, 22, 23, 24, 25, 26};
constexpr std::size_t kInnerBrows[] = {21, 22};
constexpr std::size_t kMouthCorners[] = {48, 54};

struct Posed {
  std::vector<glm::vec3> displacement;  // posed - rest, metres
  Face face;
  FaceRig rig;
};

Posed pose_at_apex(const FaceMesh& mesh, const char* family, EmotionKind emotion, float x) {
  const FacsLibrary lib;
  AuPose pose;
  pose.family = family;
  pose.blink_enabled = false;
  Emotion e;
  e[emotion] = x;
  Pcg32 rng;
  // One step long past every onset: the envelope is at its apex.
  step_pose(lib, pose, &e, 0, 5'000'000'000, rng);
  Posed out{{}, make_face(mesh, 0), FaceRig::build(mesh, lib)};
  DeformState state;
  pose_face(mesh, out.rig, state, pose.intensity, out.face, true);
  out.displacement.resize(mesh.rest_positions.size());
  for (std::size_t v = 0; v < mesh.rest_positions.size(); ++v)
    out.displacement[v] = out.face.positions[v] - mesh.rest_positions[v];
  return out;
}

template <std::size_t N>
float mean_dy_mm(const FaceMesh& mesh, const Posed& p, const std::size_t (&landmarks)[N]) {
  float sum = 0.0f;
  for (std::size_t l : landmarks) sum += p.displacement[mesh.landmarks.at(l)].y;
  return 1000.0f * sum / static_cast<float>(N);
}

// The cheek: skin vertices within 12 mm of the skin point nearest the midpoint between a lower lid
// and the mouth corner below it.
std::vector<std::uint32_t> cheek_vertices(const FaceMesh& mesh, std::size_t lid, std::size_t corner) {
  const glm::vec3 mid =
      0.5f * (mesh.rest_positions[mesh.landmarks.at(lid)] + mesh.rest_positions[mesh.landmarks.at(corner)]);
  std::vector<bool> skin(mesh.rest_positions.size(), false);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (mesh.triangle_materials[t] == MaterialClass::skin)
      for (std::uint32_t v : mesh.triangles[t]) skin[v] = true;
  std::uint32_t centre = 0;
  float best = 1e9f;
  for (std::uint32_t v = 0; v < mesh.rest_positions.size(); ++v) {
    if (!skin[v]) continue;
    const float d = glm::length(mesh.rest_positions[v] - mid);
    if (d < best) {
      best = d;
      centre = v;
    }
  }
  std::vector<std::uint32_t> out;
  for (std::uint32_t v = 0; v < mesh.rest_positions.size(); ++v)
    if (skin[v] && glm::length(mesh.rest_positions[v] - mesh.rest_positions[centre]) < 0.012f) out.push_back(v);
  return out;
}

float mean_dy_mm(const Posed& p, const std::vector<std::uint32_t>& vs) {
  float sum = 0.0f;
  for (std::uint32_t v : vs) sum += p.displacement[v].y;
  return vs.empty() ? 0.0f : 1000.0f * sum / static_cast<float>(vs.size());
}

class IctHead : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    mesh_ = test::ict_head();
    ASSERT_NE(mesh_, nullptr);
    ASSERT_EQ(mesh_->landmarks.size(), 68u) << "the loader provides the 68 ICT landmarks";
  }
  std::shared_ptr<const FaceMesh> mesh_;
};

TEST_P(IctHead, FearRaisesTheInnerBrowsAtLeast3mm) {
  const Posed p = pose_at_apex(*mesh_, GetParam(), EmotionKind::fear, 1.0f);
  for (std::size_t l : kInnerBrows) {
    const float dy = 1000.0f * p.displacement[mesh_->landmarks[l]].y;
    EXPECT_GE(dy, 3.0f) << "inner brow landmark " << l << " moved " << dy << " mm";
  }
  for (const char* region : {"brow_left", "brow_right"}) {
    const FaceRegion* r = mesh_->find_region(region);
    if (!r) continue;  // regions are the loader's; the landmarks above are the check that always runs
    float up = 0.0f;
    for (std::uint32_t v : r->vertices) up = std::max(up, p.displacement[v].y);
    EXPECT_GE(1000.0f * up, 3.0f) << region;
  }
}

TEST_P(IctHead, HappinessRaisesTheLipCornersAndTheCheeks) {
  const Posed p = pose_at_apex(*mesh_, GetParam(), EmotionKind::happiness, 1.0f);
  for (std::size_t l : kMouthCorners)
    EXPECT_GT(1000.0f * p.displacement[mesh_->landmarks[l]].y, 2.0f) << "mouth corner " << l;
  for (const auto& [lid, corner] : {std::pair<std::size_t, std::size_t>{40, 48}, {47, 54}}) {
    const auto cheek = cheek_vertices(*mesh_, lid, corner);
    ASSERT_GT(cheek.size(), 10u);
    EXPECT_GT(mean_dy_mm(p, cheek), 1.0f) << "cheek below lid " << lid;
  }
}

TEST_P(IctHead, SadnessLowersTheLipCorners) {
  const Posed p = pose_at_apex(*mesh_, GetParam(), EmotionKind::sadness, 1.0f);
  for (std::size_t l : kMouthCorners)
    EXPECT_LT(1000.0f * p.displacement[mesh_->landmarks[l]].y, -1.0f) << "mouth corner " << l;
}

TEST_P(IctHead, AngerLowersTheBrows) {
  const Posed p = pose_at_apex(*mesh_, GetParam(), EmotionKind::anger, 1.0f);
  EXPECT_LT(mean_dy_mm(*mesh_, p, kBrows), -1.0f);
}

TEST_P(IctHead, NeutralIsTheRestPoseAndNormalsAreUnit) {
  const Posed p = pose_at_apex(*mesh_, GetParam(), EmotionKind::fear, 0.0f);
  for (const glm::vec3& d : p.displacement) ASSERT_EQ(d, glm::vec3(0.0f));
  for (const glm::vec3& n : p.face.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
}

INSTANTIATE_TEST_SUITE_P(Families, IctHead, ::testing::Values("seed", "emfacs"));

TEST(IctRig, MapsTheHeadAndReportsWhatItCannotExpress) {
  const auto mesh = test::ict_head();
  ASSERT_NE(mesh, nullptr);
  const FaceRig rig = FaceRig::build(*mesh, FacsLibrary{});
  auto has = [](const auto& v, const auto& x) { return std::find(v.begin(), v.end(), x) != v.end(); };
  EXPECT_TRUE(has(rig.mapping.inexpressible_aus, au_index("AU38")));
  EXPECT_FALSE(has(rig.mapping.inexpressible_aus, au_index("AU12")));
  EXPECT_TRUE(has(rig.mapping.unmapped_targets, std::string("mouthClose")));
  EXPECT_FALSE(has(rig.mapping.unmapped_targets, std::string("browDown_L")));
  EXPECT_TRUE(has(rig.mapping.unmapped_targets, std::string("cheekSquint_L")))
      << "cheekRaiser is ICT's dedicated AU6 shape";
  // Every face-driving target that FACS explains is driven: only the non-FACS ones remain.
  for (const std::string& t : rig.mapping.unmapped_targets)
    EXPECT_TRUE(t == "mouthClose" || t == "mouthLeft" || t == "mouthRight" || t.rfind("PupilDilate", 0) == 0 ||
                t.rfind("cheekSquint", 0) == 0)
        << t;
}

}  // namespace
}  // namespace xf::facs
