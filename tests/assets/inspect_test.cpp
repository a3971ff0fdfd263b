// `xf inspect` as a process: one JSON document on stdout; on failure the error as JSON and exit
// status 1, never a signal. Skipped when the xf tool is not built in this tree.
#include <sys/wait.h>

#include <array>
#include <cstdio>

#include "test_util.hpp"

namespace {
using namespace xf_test;

const fs::path xf_tool = fs::path(XF_BINARY_DIR) / "modules" / "cli" / "xf";

struct ToolRun {
  int status = -1;
  std::string out;
};

ToolRun inspect(const std::string& args) {
  ToolRun r;
  FILE* p = popen((xf_tool.string() + " inspect " + args + " 2>/dev/null").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  r.status = pclose(p);
  return r;
}

TEST(Inspect, IctHeadAsJson) {
  if (!fs::exists(xf_tool)) GTEST_SKIP() << "xf tool not built";
  const ToolRun r = inspect(assets + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
  ASSERT_TRUE(WIFEXITED(r.status));
  EXPECT_EQ(WEXITSTATUS(r.status), 0);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["face"]["vertices"], 28911);
  EXPECT_EQ(j["meshes"][0]["morph_targets"].size(), 57u);
  EXPECT_EQ(j["rig"]["convention"], "arkit52");
  EXPECT_EQ(j["regions"].size(), 19u);
  EXPECT_EQ(j["units"]["unit"], "m");
  EXPECT_EQ(j["meshes"][0]["primitives"].size(), 12u);
  const ToolRun cm = inspect(assets + "/ict-facekit/ICTFaceModel_57targets_sparse.glb --units cm --no-landmarks");
  const json k = json::parse(cm.out);
  EXPECT_EQ(k["units"]["unit"], "cm");
  EXPECT_EQ(k["regions"][0]["source"], "automatic");
}

TEST(Inspect, FailuresAreJsonAndExitOne) {
  if (!fs::exists(xf_tool)) GTEST_SKIP() << "xf tool not built";
  TempDir dir;
  Quad q;
  q.gltf["buffers"][0]["uri"] = "../../etc/passwd";
  const fs::path escape = q.write(dir.path(), "escape");
  auto ict = read_bytes(assets + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
  ict.resize(1000);
  write_bytes(dir.path() / "cut.glb", ict);
  write_bytes(dir.path() / "empty.glb", {});
  for (const auto& [file, code] :
       std::vector<std::pair<fs::path, std::string>>{{escape, "path_escape"},
                                                     {dir.path() / "cut.glb", "truncated"},
                                                     {dir.path() / "empty.glb", "empty_file"},
                                                     {dir.path() / "missing.glb", "file_not_found"}}) {
    const ToolRun r = inspect(file.string());
    ASSERT_TRUE(WIFEXITED(r.status)) << file;
    EXPECT_EQ(WEXITSTATUS(r.status), 1) << file;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["error"]["code"], code) << file;
  }
  const ToolRun r = inspect(escape.string() + " --units furlong");
  ASSERT_TRUE(WIFEXITED(r.status));
  EXPECT_NE(WEXITSTATUS(r.status), 0);
}
}  // namespace
