// Frame time of the renderer at 1280×720, 4× MSAA, on the ICT head (28,911 vertices): the neutral
// face, and the full extreme expression (every morph target at 0.6, per-vertex blush colour,
// wetness, 600 droplets, texture sweat with sliding decals). Each iteration streams the geometry,
// draws, resolves and reads the frame back (the read-back waits for the GPU, so the time is the
// whole frame, not just command submission). Run under xvfb-run; see README.md for figures.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include <xf/assets/loader.hpp>
#include <xf/math/rng.hpp>
#include <xf/render/context.hpp>
#include <xf/render/error.hpp>
#include <xf/render/renderer.hpp>

namespace {

using namespace xf::render;

struct Scene {
  std::unique_ptr<GlContext> context;
  std::unique_ptr<Renderer> renderer;
  std::unique_ptr<Renderer> renderer_no_msaa;  // to show what the 4 samples cost on the CPU
  std::shared_ptr<const xf::FaceMesh> mesh;
  std::vector<glm::vec3> positions, normals, colours;
  std::vector<float> wetness;
  std::vector<Droplet> droplets;
};

// Rest + Σ w·Δ, and area-weighted normals of the result (what the expression stage hands over).
void deform(const xf::FaceMesh& mesh, float weight, std::vector<glm::vec3>& positions,
            std::vector<glm::vec3>& normals) {
  positions = mesh.rest_positions;
  for (const xf::MorphTarget& t : mesh.morph_targets)
    for (std::size_t i = 0; i < t.vertices.size(); ++i) positions[t.vertices[i]] += weight * t.position_deltas[i];
  normals.assign(positions.size(), glm::vec3(0.0f));
  for (const auto& tri : mesh.triangles) {
    const glm::vec3 n = glm::cross(positions[tri[1]] - positions[tri[0]], positions[tri[2]] - positions[tri[0]]);
    for (std::uint32_t v : tri) normals[v] += n;
  }
  for (std::size_t v = 0; v < normals.size(); ++v) {
    const float l = glm::length(normals[v]);
    normals[v] = l > 0.0f ? normals[v] / l : mesh.rest_normals[v];
  }
}

Scene& scene() {
  static Scene s = [] {
    Scene sc;
    sc.context = std::make_unique<GlContext>(ContextOptions{1280, 720, false, false, "xf_render_bench"});
    sc.renderer = std::make_unique<Renderer>(RendererOptions{1280, 720, 4});
    sc.renderer_no_msaa = std::make_unique<Renderer>(RendererOptions{1280, 720, 0});
    const xf::LoadResult r =
        xf::load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
    if (!r.face) throw RenderError("load", r.error ? r.error->message : "cannot load the ICT head");
    sc.mesh = r.face;
    deform(*sc.mesh, 0.6f, sc.positions, sc.normals);
    const FaceFrame& f = sc.renderer->face_frame(*sc.mesh);
    sc.colours.resize(sc.positions.size());
    sc.wetness.resize(sc.positions.size());
    for (std::size_t v = 0; v < sc.positions.size(); ++v) {
      const glm::vec3 p = sc.mesh->rest_positions[v];
      const float cheek =
          std::exp(-glm::dot(glm::vec2(p) - glm::vec2(f.left_cheek), glm::vec2(p) - glm::vec2(f.left_cheek)) / 4e-4f);
      sc.colours[v] = glm::mix(glm::vec3(0.50f, 0.31f, 0.23f), glm::vec3(0.55f, 0.22f, 0.2f), cheek);
      sc.wetness[v] = p.y > f.brow_y ? 0.4f : 0.0f;
    }
    xf::Pcg32 rng = xf::Pcg32::seeded(1);
    for (int i = 0; i < 600; ++i)  // braces: their elements are evaluated in order, a call's arguments are not
      sc.droplets.push_back(
          {f.forehead + glm::vec3{rng.uniform(-0.05f, 0.05f), rng.uniform(-0.02f, 0.03f), rng.uniform(-0.01f, 0.003f)},
           rng.uniform(0.0006f, 0.002f)});
    return sc;
  }();
  return s;
}

FrameDesc frame(const Scene& s, bool extreme) {
  FrameDesc fd;
  fd.camera = preset_camera(CameraPreset::front, s.renderer->face_frame(*s.mesh), 1280.0f / 720.0f);
  FaceInstance inst;
  inst.mesh = s.mesh.get();
  if (extreme) {
    inst.positions = s.positions;
    inst.normals = s.normals;
    inst.skin_albedo = s.colours;
    inst.wetness = s.wetness;
    inst.oiliness = 0.8f;
    inst.tear_film = 1.0f;
    inst.texture_sweat = {1.0f, 3.0f, xf::SweatPattern::forehead, 6.0, 3u};
    fd.droplets = s.droplets;
  }
  fd.faces.push_back(inst);
  return fd;
}

void run(benchmark::State& state, bool extreme, bool msaa = true) {
  Scene* s = nullptr;
  try {
    s = &scene();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const FrameDesc fd = frame(*s, extreme);
  Renderer& r = msaa ? *s->renderer : *s->renderer_no_msaa;
  for (auto _ : state) {
    r.render(fd);
    Image img = r.read_pixels();
    benchmark::DoNotOptimize(img.rgba.data());
  }
  state.counters["triangles"] = static_cast<double>(r.stats().triangles);
  state.counters["droplets"] = static_cast<double>(r.stats().droplets);
  state.counters["msaa"] = static_cast<double>(r.stats().msaa_samples);
  state.SetLabel(s->context->renderer_name());
}

void BM_FrameNeutral1280x720(benchmark::State& state) { run(state, false); }
void BM_FrameExtremeWithParticles1280x720(benchmark::State& state) { run(state, true); }

void BM_FrameNeutral1280x720NoMsaa(benchmark::State& state) { run(state, false, false); }

BENCHMARK(BM_FrameNeutral1280x720)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_FrameNeutral1280x720NoMsaa)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_FrameExtremeWithParticles1280x720)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
