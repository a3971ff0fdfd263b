// Skin colour benchmarks (figures and commands in README.md here).
#include <benchmark/benchmark.h>

#include <components/emotion.hpp>
#include <components/skin_tone.hpp>
#include <memory>
#include <string>
#include <systems/blush/blush_system.hpp>
#include <xf/skin/skin_model.hpp>
#include <xf/skin/skin_table.hpp>
#ifdef XF_HAVE_ASSET_LOADER
#include <xf/assets/loader.hpp>
#endif

namespace {

const xf::skin::SkinModel& model() {
  static const xf::skin::SkinModel m;
  return m;
}

void BM_ModelConstruct(benchmark::State& state) {
  const auto& data = xf::skin::embedded_spectra();  // parse once, outside the loop
  for (auto _ : state) benchmark::DoNotOptimize(xf::skin::SkinModel(data));
}
BENCHMARK(BM_ModelConstruct)->Unit(benchmark::kMicrosecond);

void BM_TableBuild(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(xf::skin::SkinTable::build(model()));
  state.counters["entries"] = static_cast<double>(xf::skin::SkinTable::build(model()).entries());
}
BENCHMARK(BM_TableBuild)->Unit(benchmark::kMillisecond);

// One direct spectral evaluation: both layers over 81 wavelengths, stacked, integrated to XYZ.
void BM_DirectSample(benchmark::State& state) {
  xf::skin::SkinParams p{0.043, 0.7, 0.03, 0.93};
  for (auto _ : state) {
    benchmark::DoNotOptimize(model().xyz(p));
    p.hemoglobin = p.hemoglobin < 0.09 ? p.hemoglobin + 0.001 : 0.01;  // defeat any caching
  }
}
BENCHMARK(BM_DirectSample)->Unit(benchmark::kMicrosecond);

void BM_TableSample(benchmark::State& state) {
  static const xf::skin::SkinTable table = xf::skin::SkinTable::build(model());
  xf::skin::SkinParams p{0.043, 0.7, 0.03, 0.93};
  for (auto _ : state) {
    benchmark::DoNotOptimize(table.linear_rgb(p));
    p.hemoglobin = p.hemoglobin < 0.09 ? p.hemoglobin + 0.001 : 0.01;
  }
}
BENCHMARK(BM_TableSample)->Unit(benchmark::kNanosecond);

#ifdef XF_HAVE_ASSET_LOADER
// Per-vertex colour of every vertex of the ICT head through the table, as the blush system does it
// each tick: slice the table at the character's melanin, blend region blood per vertex, look up.
void BM_IctHeadVertexColour(benchmark::State& state) {
  static const xf::LoadResult loaded =
      xf::load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
  if (!loaded.face) {
    state.SkipWithError(
        ("ICT head did not load: " + (loaded.error ? loaded.error->message : std::string("?"))).c_str());
    return;
  }
  const xf::FaceMesh& mesh = *loaded.face;
  xf::SkinTone tone = xf::skin_tone_preset(xf::Fitzpatrick::III);
  const xf::BlushMeshData data = xf::build_blush_mesh_data(mesh, tone.blush.blend_radius_m);
  // Regions mid-blush (anger for 3 s), so every influenced vertex does real work.
  xf::Emotion anger;
  anger[xf::EmotionKind::anger] = 1.0f;
  for (int i = 0; i < 180; ++i) xf::update_region_blood(tone, data.responses, anger, 1.0f / 60.0f);
  const xf::skin::SkinTable& table = *xf::default_skin_table().table;
  std::vector<glm::vec3> rgb;
  std::vector<glm::vec2> blood;
  for (auto _ : state) {
    const xf::skin::BloodSlice slice = table.slice(tone.melanin, tone.eumelanin_ratio);
    xf::shade_vertices(data, tone.regions, tone.rest, slice, rgb, blood);
    benchmark::DoNotOptimize(rgb.data());
    benchmark::ClobberMemory();
  }
  state.counters["vertices"] = static_cast<double>(mesh.rest_positions.size());
  state.counters["influenced"] = static_cast<double>(data.influenced_vertices);
  state.counters["regions"] = static_cast<double>(mesh.regions.size());
}
BENCHMARK(BM_IctHeadVertexColour)->Unit(benchmark::kMicrosecond);

void BM_IctHeadFalloffBuild(benchmark::State& state) {
  static const xf::LoadResult loaded =
      xf::load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
  if (!loaded.face) {
    state.SkipWithError("ICT head did not load");
    return;
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(xf::build_blush_mesh_data(*loaded.face, xf::BlushDynamics{}.blend_radius_m));
}
BENCHMARK(BM_IctHeadFalloffBuild)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

BENCHMARK_MAIN();
