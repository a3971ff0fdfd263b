// Assets benchmarks (see README.md here for figures and the exact command).
//   BM_IctFileToReadyFace        ICT head: file -> validated -> tinygltf -> sparse targets ->
//                                topology -> regions (the whole load_face).
//   BM_LeePerrySmithDracoLoad    the Draco Lee Perry-Smith GLB through load_face (decode included).
//   BM_DracoDecoderTool          Debian's draco_decoder on the same Draco stream (extracted from
//                                that GLB to a .drc), process start and PLY write included; its own
//                                "N ms to decode" figure is reported as the counter tool_decode_ms.
#include <benchmark/benchmark.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <xf/assets/loader.hpp>

namespace {

const std::string assets = XF_TEST_ASSETS_DIR;
const std::string ict = assets + "/ict-facekit/ICTFaceModel_57targets_sparse.glb";
const std::string lps_draco = assets + "/leeperrysmith/LeePerrySmith_draco.glb";

void BM_IctFileToReadyFace(benchmark::State& state) {
  for (auto _ : state) {
    xf::LoadResult r = xf::load_face(ict);
    if (!r.face) state.SkipWithError(r.error->message.c_str());
    benchmark::DoNotOptimize(r.face);
  }
}
BENCHMARK(BM_IctFileToReadyFace)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_LeePerrySmithDracoLoad(benchmark::State& state) {
  for (auto _ : state) {
    xf::LoadResult r = xf::load_face(lps_draco);
    if (!r.face) state.SkipWithError(r.error->message.c_str());
    benchmark::DoNotOptimize(r.face);
  }
}
BENCHMARK(BM_LeePerrySmithDracoLoad)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The Draco bitstream of the GLB's one primitive, written to a .drc for draco_decoder.
std::filesystem::path extract_drc() {
  std::ifstream in(lps_draco, std::ios::binary);
  std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint32_t jlen = 0;
  std::memcpy(&jlen, b.data() + 12, 4);
  const nlohmann::json g = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + jlen);
  const auto view =
      g["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"].get<std::size_t>();
  const auto off = g["bufferViews"][view].value("byteOffset", std::size_t{0});
  const auto len = g["bufferViews"][view]["byteLength"].get<std::size_t>();
  const std::size_t bin = 20 + jlen + 8;
  const auto path = std::filesystem::temp_directory_path() / "xf_bench_lps.drc";
  std::ofstream(path, std::ios::binary).write(b.data() + bin + off, static_cast<std::streamsize>(len));
  return path;
}

void BM_DracoDecoderTool(benchmark::State& state) {
  const auto drc = extract_drc();
  const auto ply = std::filesystem::temp_directory_path() / "xf_bench_lps.ply";
  const std::string cmd = "draco_decoder -i " + drc.string() + " -o " + ply.string();
  double tool_ms = 0.0;
  std::int64_t runs = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) {
      state.SkipWithError("cannot run draco_decoder");
      break;
    }
    std::array<char, 512> line{};
    std::string out;
    while (std::fgets(line.data(), static_cast<int>(line.size()), p)) out += line.data();
    const int rc = pclose(p);
    const auto t1 = std::chrono::steady_clock::now();
    if (rc != 0) {
      state.SkipWithError("draco_decoder failed (is the draco package installed?)");
      break;
    }
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    // "Decoded geometry saved to ... (9 ms to decode)"
    if (const auto at = out.find(" ms to decode"); at != std::string::npos) {
      auto start = out.rfind('(', at);
      tool_ms += std::atof(out.c_str() + start + 1);
      ++runs;
    }
  }
  if (runs > 0) state.counters["tool_decode_ms"] = tool_ms / static_cast<double>(runs);
}
BENCHMARK(BM_DracoDecoderTool)->Unit(benchmark::kMillisecond)->UseManualTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
