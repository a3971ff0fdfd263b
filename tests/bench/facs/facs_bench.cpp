// Expression stage cost on the ICT head (28,911 vertices, 57 sparse morph targets), one core.
// Figures and the exact command: README.md here.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <string>

#include <components/au_pose.hpp>
#include <components/emotion.hpp>
#include <components/face.hpp>
#include <systems/expression/expression_system.hpp>
#include <xf/assets/loader.hpp>
#include <xf/ecs/clock.hpp>

namespace {

std::shared_ptr<const xf::FaceMesh> ict() {
  static const auto mesh = [] {
    const auto r = xf::load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
    if (!r.face) {
      std::fprintf(stderr, "cannot load the ICT head: %s\n", r.error ? r.error->message.c_str() : "?");
      std::abort();
    }
    return r.face;
  }();
  return mesh;
}

// A world at 60 Hz with the expression stage and one ICT face (Face only: each benchmark adds its
// Emotion and AuPose).
struct ExpressionScene {
  xf::World world;
  xf::Schedule schedule;
  xf::Entity face;
  ExpressionScene() {
    xf::install_core(world, 42, xf::FixedClock::with_rate(60));
    world.set_resource<xf::FaceLibrary>("face_library", {}, xf::Persistence::transient);
    xf::install_expression(world, schedule);
    const auto id = world.resource<xf::FaceLibrary>().add(ict());
    face = world.create();
    world.add<xf::Face>(face, xf::make_face(*ict(), id));
  }
};

// Every AU slot set by hand, to a value that changes every call: all 57 targets' weights change,
// so every morphed vertex is rebuilt — the worst case for the incremental path.
void all_aus_moving(xf::AuPose& pose, int phase) {
  for (std::size_t i = 0; i < xf::au_slot_count; ++i) {
    pose.manual_active[i] = 1;
    pose.manual[i] = 0.3f + 0.2f * static_cast<float>((phase + static_cast<int>(i)) % 3);
  }
}

// The headline figure: the whole expression system (Emotion -> AUs -> envelopes -> weights ->
// positions + normals + previous_positions) for one face per tick, with a full expression always
// in motion: the emotion swings between fear and happiness+anger every 0.2 s, so every tick is
// mid-onset or mid-offset for most AUs.
void BM_ExpressionSystem_IctFace_ExpressionInMotion(benchmark::State& state) {
  ExpressionScene scene;
  xf::World& world = scene.world;
  xf::Schedule& schedule = scene.schedule;
  const xf::Entity e = scene.face;
  world.add<xf::Emotion>(e);
  world.add<xf::AuPose>(e);
  std::uint64_t moved = 0;
  for (auto _ : state) {
    auto& emo = world.get<xf::Emotion>(e);
    const bool a = (xf::clock(world).tick / 12) % 2 == 0;
    emo[xf::EmotionKind::fear] = a ? 1.0f : 0.0f;
    emo[xf::EmotionKind::happiness] = a ? 0.0f : 0.8f;
    emo[xf::EmotionKind::anger] = a ? 0.0f : 0.5f;
    const std::uint64_t before = world.get<xf::Face>(e).revision;
    xf::run_fixed_tick(world, schedule);
    moved += world.get<xf::Face>(e).revision - before;
  }
  state.counters["moving_ticks_%"] = 100.0 * static_cast<double>(moved) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ExpressionSystem_IctFace_ExpressionInMotion)->Unit(benchmark::kMicrosecond);

// The same face holding a full fear expression at its apex (blinking off): nothing changes, so the
// tick costs the AU update and a comparison of the weights — what "touch only what changed" buys.
void BM_ExpressionSystem_IctFace_HeldExpression(benchmark::State& state) {
  ExpressionScene scene;
  xf::World& world = scene.world;
  xf::Schedule& schedule = scene.schedule;
  const xf::Entity e = scene.face;
  world.add<xf::Emotion>(e)[xf::EmotionKind::fear] = 1.0f;
  world.add<xf::AuPose>(e).blink_enabled = false;
  for (int i = 0; i < 120; ++i) xf::run_fixed_tick(world, schedule);  // past every onset
  for (auto _ : state) xf::run_fixed_tick(world, schedule);
}
BENCHMARK(BM_ExpressionSystem_IctFace_HeldExpression)->Unit(benchmark::kMicrosecond);

// Deformation only, every target's weight changing every call.
void BM_PoseFace_IctFace_AllTargetsChanging(benchmark::State& state) {
  const auto mesh = ict();
  const xf::facs::FacsLibrary lib;
  const auto rig = xf::facs::FaceRig::build(*mesh, lib);
  xf::Face face = xf::make_face(*mesh, 0);
  xf::facs::DeformState ds;
  std::array<float, xf::au_slot_count> intensity{};
  xf::facs::pose_face(*mesh, rig, ds, intensity, face, true);
  int phase = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < xf::au_slot_count; ++i)
      intensity[i] = 0.3f + 0.2f * static_cast<float>((phase + static_cast<int>(i)) % 3);
    ++phase;
    xf::facs::pose_face(*mesh, rig, ds, intensity, face, false);
    benchmark::DoNotOptimize(face.positions.data());
  }
}
BENCHMARK(BM_PoseFace_IctFace_AllTargetsChanging)->Unit(benchmark::kMicrosecond);

// For comparison: rebuilding the whole mesh from rest (what a restore or a first tick does).
void BM_PoseFace_IctFace_FullRebuild(benchmark::State& state) {
  const auto mesh = ict();
  const xf::facs::FacsLibrary lib;
  const auto rig = xf::facs::FaceRig::build(*mesh, lib);
  xf::Face face = xf::make_face(*mesh, 0);
  xf::facs::DeformState ds;
  std::array<float, xf::au_slot_count> intensity{};
  intensity.fill(0.5f);
  for (auto _ : state) {
    xf::facs::pose_face(*mesh, rig, ds, intensity, face, true);
    benchmark::DoNotOptimize(face.positions.data());
  }
}
BENCHMARK(BM_PoseFace_IctFace_FullRebuild)->Unit(benchmark::kMicrosecond);

// AU side alone: targets, envelopes, blink, rules for one pose with every AU set by hand.
void BM_StepPose_AllAus(benchmark::State& state) {
  const xf::facs::FacsLibrary lib;
  xf::AuPose pose;
  xf::Emotion emo;
  emo[xf::EmotionKind::fear] = 1.0f;
  xf::Pcg32 rng;
  std::int64_t t = 0;
  int phase = 0;
  for (auto _ : state) {
    all_aus_moving(pose, phase++ / 10);
    xf::facs::step_pose(lib, pose, &emo, t, t + 16'666'667, rng);
    t += 16'666'667;
    benchmark::DoNotOptimize(pose.intensity.data());
  }
}
BENCHMARK(BM_StepPose_AllAus)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
