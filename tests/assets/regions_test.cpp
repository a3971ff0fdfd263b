// Regions: the landmark and automatic routes agree on the ICT head, and the automatic route works
// on a head it has not been tuned on in name or units (ICT renamed to Apple's ARKit spelling, its
// landmarks removed, written in centimetres).
#include <xf/assets/regions.hpp>

#include "test_util.hpp"

namespace {
using namespace xf_test;
const std::string ict = assets + "/ict-facekit/ICTFaceModel_57targets_sparse.glb";

void expect_agreement(const std::vector<xf::FaceRegion>& reference, const std::vector<xf::FaceRegion>& derived) {
  EXPECT_EQ(reference.size(), 19u);
  for (const auto& a : reference) {
    const auto b =
        std::find_if(derived.begin(), derived.end(), [&](const xf::FaceRegion& x) { return x.name == a.name; });
    ASSERT_NE(b, derived.end()) << a.name;
    const auto g = xf::region_agreement(a, *b);
    ::testing::Test::RecordProperty(a.name, std::to_string(g.a_core_in_b) + " / " + std::to_string(g.b_core_in_a));
    EXPECT_GE(g.worst(), 0.8) << a.name << ": landmark core in automatic " << g.a_core_in_b
                              << ", automatic core in landmark " << g.b_core_in_a;
  }
}

TEST(Regions, LandmarksAndAutomaticAgreeOnIct) {
  const xf::LoadResult r = xf::load_face(ict);
  ASSERT_TRUE(r.face);
  std::vector<std::string> warnings;
  const auto lm = xf::derive_regions(*r.face, xf::RegionSource::landmarks, &warnings);
  const auto au = xf::derive_regions(*r.face, xf::RegionSource::automatic, &warnings);
  for (const auto& w : warnings) ADD_FAILURE() << w;
  expect_agreement(lm, au);
  for (const auto& reg : au) EXPECT_EQ(reg.source, xf::RegionSource::automatic);
}

TEST(Regions, AutomaticOnARenamedCentimetreHead) {
  TempDir dir;
  auto bytes = read_bytes(ict);
  std::uint32_t jlen;
  std::memcpy(&jlen, bytes.data() + 12, 4);
  json g = json::parse(bytes.begin() + 20, bytes.begin() + 20 + jlen);
  json& extras = g["meshes"][0]["extras"];
  for (json& n : extras["targetNames"]) {
    std::string s = n.get<std::string>();
    if (s.size() > 2 && s.compare(s.size() - 2, 2, "_L") == 0)
      s = s.substr(0, s.size() - 2) + "Left";
    else if (s.size() > 2 && s.compare(s.size() - 2, 2, "_R") == 0)
      s = s.substr(0, s.size() - 2) + "Right";
    n = s;
  }
  extras.erase("landmarks_multiPIE68_ictVertexIndices");
  g["nodes"][0]["scale"] = {100.0, 100.0, 100.0};
  const std::vector<std::uint8_t> out = replace_glb_json(bytes, g);
  write_bytes(dir.path() / "renamed_cm.glb", out);

  const xf::LoadResult r = xf::load_face(dir.path() / "renamed_cm.glb");
  ASSERT_TRUE(r.face) << r.error->message;
  EXPECT_EQ(r.scene.units, xf::Units::centimetres);
  EXPECT_TRUE(r.face->landmarks.empty());
  EXPECT_EQ(r.scene.rig_convention, "arkit52");
  ASSERT_EQ(r.face->regions.size(), 19u);
  for (const auto& reg : r.face->regions) EXPECT_EQ(reg.source, xf::RegionSource::automatic) << reg.name;
  const xf::LoadResult original = xf::load_face(ict);
  ASSERT_TRUE(original.face);
  expect_agreement(xf::derive_regions(*original.face, xf::RegionSource::landmarks), r.face->regions);
}

TEST(Regions, NoArkitTargetsMeansNoAutomaticRegionsAndAWarning) {
  const xf::LoadResult r = xf::load_face(assets + "/leeperrysmith/LeePerrySmith.glb");
  ASSERT_TRUE(r.face);
  EXPECT_TRUE(r.face->regions.empty());
  EXPECT_TRUE(std::any_of(r.warnings.begin(), r.warnings.end(),
                          [](const std::string& w) { return w.find("ARKit") != std::string::npos; }));
}
}  // namespace
