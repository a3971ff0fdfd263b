// xf::load_face_from_memory: the same faces and the same refusals as load_face, with no folder
// behind the bytes (external files do not exist; no sidecar).
#include "test_util.hpp"

namespace {
using namespace xf_test;

xf::LoadResult from_memory(const std::vector<std::uint8_t>& bytes, const xf::LoadOptions& o = {}) {
  return xf::load_face_from_memory(bytes, o);
}

std::vector<std::uint8_t> text_bytes(const std::string& s) { return {s.begin(), s.end()}; }

void expect_same_face(const xf::LoadResult& a, const xf::LoadResult& b) {
  ASSERT_TRUE(a.face) << a.error->message;
  ASSERT_TRUE(b.face) << b.error->message;
  EXPECT_EQ(a.face->rest_positions, b.face->rest_positions);
  EXPECT_EQ(a.face->rest_normals, b.face->rest_normals);
  EXPECT_EQ(a.face->triangles, b.face->triangles);
  EXPECT_EQ(a.face->topology.weld, b.face->topology.weld);
  ASSERT_EQ(a.face->morph_targets.size(), b.face->morph_targets.size());
  for (std::size_t t = 0; t < a.face->morph_targets.size(); ++t) {
    EXPECT_EQ(a.face->morph_targets[t].vertices, b.face->morph_targets[t].vertices);
    EXPECT_EQ(a.face->morph_targets[t].position_deltas, b.face->morph_targets[t].position_deltas);
  }
  EXPECT_EQ(a.face->regions.size(), b.face->regions.size());
}

TEST(FromMemory, IctHeadIsTheSameAsFromItsFile) {
  const std::string path = assets + "/ict-facekit/ICTFaceModel_57targets_sparse.glb";
  const xf::LoadResult file = xf::load_face(path);
  const xf::LoadResult mem = from_memory(read_bytes(path));
  expect_same_face(file, mem);
  EXPECT_EQ(mem.scene.rig_convention, file.scene.rig_convention);
}

TEST(FromMemory, DracoAndMeshoptFilesLoad) {
  for (const char* name : {"/draco-box/google-draco/Box_Draco.glb", "/unsupported-ext/BoxMeshopt.glb",
                           "/leeperrysmith/LeePerrySmith_draco.glb"}) {
    const xf::LoadResult file = xf::load_face(assets + name);
    const xf::LoadResult mem = from_memory(read_bytes(assets + name));
    expect_same_face(file, mem);
  }
}

TEST(FromMemory, GltfJsonWithDataUriLoads) {
  TempDir dir;
  Quad q;
  const fs::path p = q.write(dir.path(), "quad");  // buffer embedded as a data: URI
  const xf::LoadResult mem = from_memory(read_bytes(p));
  expect_same_face(xf::load_face(p), mem);
  EXPECT_EQ(mem.face->triangles.size(), 2u);
  expect_same_face(xf::load_face(p), from_memory(q.glb()));
}

TEST(FromMemory, ExternalFilesAreRefusedWithTheFileLoadersChecks) {
  TempDir dir;
  Quad q;
  const fs::path p = q.write(dir.path(), "external", "quad.bin");  // quad.bin exists beside it, unused from memory
  const xf::LoadResult r = from_memory(read_bytes(p));
  ASSERT_FALSE(r.face);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(r.error->code, "file_not_found");
  EXPECT_EQ(r.error->json_pointer, "/buffers/0/uri");
  EXPECT_NE(r.error->message.find("memory"), std::string::npos) << r.error->message;
  const std::vector<std::pair<std::string, std::string>> cases{{"../outside.bin", "path_escape"},
                                                               {"/etc/passwd", "absolute_path"},
                                                               {"http://example.com/x.bin", "uri_scheme"},
                                                               {"file:///etc/passwd", "uri_scheme"},
                                                               {"%2Fetc%2Fpasswd", "absolute_path"}};
  for (const auto& [uri, code] : cases) {
    Quad e;
    e.gltf["buffers"][0]["uri"] = uri;
    const xf::LoadResult f = xf::load_face(e.write(dir.path(), "case"));
    const xf::LoadResult m = from_memory(read_bytes(dir.path() / "case.gltf"));
    ASSERT_TRUE(f.error && m.error) << uri;
    EXPECT_EQ(m.error->code, code) << uri;
    EXPECT_EQ(m.error->code, f.error->code) << uri;
    EXPECT_EQ(m.error->json_pointer, "/buffers/0/uri") << uri;
  }
  Quad img;
  img.gltf["images"] = {{{"uri", "face.png"}}};
  const xf::LoadResult i = from_memory(read_bytes(img.write(dir.path(), "img")));
  ASSERT_TRUE(i.error);
  EXPECT_EQ(i.error->code, "file_not_found");
  EXPECT_EQ(i.error->json_pointer, "/images/0/uri");
}

TEST(FromMemory, BrokenBytesGetTheFileLoadersCodes) {
  EXPECT_EQ(from_memory({}).error->code, "empty_file");
  EXPECT_EQ(from_memory(text_bytes("{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [")).error->code, "bad_json");
  EXPECT_EQ(from_memory(text_bytes(std::string(100000, '[') + std::string(100000, ']'))).error->code, "bad_json");
  EXPECT_EQ(from_memory(text_bytes(R"({"asset": {"version": "1.0"}})")).error->code, "unsupported_version");
  EXPECT_EQ(from_memory(text_bytes(R"({"asset": {"version": "2.0"}})")).error->code, "no_mesh");
  Quad q;
  auto glb = q.glb();
  glb.resize(glb.size() - 1);
  EXPECT_EQ(from_memory(glb).error->code, "truncated");
  auto ict = read_bytes(assets + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
  ict.resize(ict.size() / 2);
  EXPECT_EQ(from_memory(ict).error->code, "truncated");
}

TEST(FromMemory, NoSidecarIsRead) {
  // The same bytes from a file with a broken sidecar beside it fail; from memory there is none.
  TempDir dir;
  Quad q;
  const fs::path p = q.write(dir.path(), "side");
  std::ofstream(dir.path() / "side.regions.json") << "not json";
  EXPECT_EQ(xf::load_face(p).error.value_or(xf::LoadError{}).code, "bad_sidecar");
  EXPECT_TRUE(from_memory(read_bytes(p)).face);
}
}  // namespace
