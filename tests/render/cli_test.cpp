// `xf render` end to end (when the xf tool is built): frames + contact sheet + JSON, the same state
// hash and the same frames twice, and the clear no-display error.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

#ifdef XF_RENDER_CLI_PATH
struct ToolRun {
  int status = -1;
  std::string out;
};

ToolRun run(const std::string& cmd) {
  ToolRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) r.out += buf.data();
  r.status = pclose(p);
  return r;
}

std::string field(const std::string& json, const std::string& name) {
  const auto at = json.find("\"" + name + "\": ");
  if (at == std::string::npos) return "";
  const auto start = at + name.size() + 4;
  return json.substr(start, json.find_first_of(",}", start) - start);
}

std::string bytes(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

const std::string head = std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb";

TEST(RenderCli, WritesFramesContactSheetAndJson) {
  const auto dir = std::filesystem::temp_directory_path() / "xf_render_cli_test";
  std::filesystem::remove_all(dir);
  const std::string cmd =
      std::string("'") + XF_RENDER_CLI_PATH + "' render '" + head +
      "' --expression fear --sweat texture --seconds 1 --fps 3 --size 160x120 --camera forehead --out '";
  const ToolRun a = run(cmd + (dir / "a").string() + "'");
  ASSERT_TRUE(WIFEXITED(a.status) && WEXITSTATUS(a.status) == 0) << a.out;
  EXPECT_EQ(field(a.out, "frames"), "3") << a.out;
  EXPECT_EQ(field(a.out, "sweat"), "\"texture\"");
  EXPECT_FALSE(field(a.out, "wall_ms_per_frame").empty());
  for (const char* f : {"frame_0000.png", "frame_0001.png", "frame_0002.png", "contact_sheet.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / "a" / f)) << f;
  // Same inputs: same simulation state and bit-identical frames.
  const ToolRun b = run(cmd + (dir / "b").string() + "'");
  ASSERT_TRUE(WIFEXITED(b.status) && WEXITSTATUS(b.status) == 0) << b.out;
  EXPECT_EQ(field(a.out, "state_hash"), field(b.out, "state_hash"));
  EXPECT_EQ(bytes(dir / "a" / "frame_0002.png"), bytes(dir / "b" / "frame_0002.png"));
  std::filesystem::remove_all(dir);
}

TEST(RenderCli, BadArgumentsAndNoDisplayAreJsonErrors) {
  const ToolRun bad = run(std::string("'") + XF_RENDER_CLI_PATH + "' render '" + head + "' --camera top --out /tmp/x");
  EXPECT_TRUE(WIFEXITED(bad.status) && WEXITSTATUS(bad.status) == 2) << bad.out;
  EXPECT_NE(bad.out.find("\"usage\""), std::string::npos) << bad.out;
  const ToolRun none = run(std::string("env -u DISPLAY '") + XF_RENDER_CLI_PATH + "' render '" + head +
                           "' --seconds 0.1 --out /tmp/xf_render_cli_nodisplay");
  ASSERT_TRUE(WIFEXITED(none.status)) << "died by a signal";
  EXPECT_EQ(WEXITSTATUS(none.status), 1);
  EXPECT_NE(none.out.find("\"no_display\""), std::string::npos) << none.out;
  EXPECT_NE(none.out.find("xvfb-run"), std::string::npos) << none.out;
}
TEST(RenderCli, ViewerRunsFramesAndDrawsItsPanel) {
  const auto shot = std::filesystem::temp_directory_path() / "xf_view_cli_test.png";
  std::filesystem::remove(shot);
  const ToolRun v = run(std::string("'") + XF_RENDER_CLI_PATH + "' view '" + head +
                        "' --size 480x270 --expression fear --frames 3 --screenshot '" + shot.string() + "'");
  ASSERT_TRUE(WIFEXITED(v.status) && WEXITSTATUS(v.status) == 0) << v.out;
  EXPECT_EQ(field(v.out, "frames"), "3") << v.out;
  ASSERT_TRUE(std::filesystem::exists(shot));
  EXPECT_GT(std::filesystem::file_size(shot), 5000u);  // face and panel, not a blank window
  std::filesystem::remove(shot);
}
#endif

}  // namespace
