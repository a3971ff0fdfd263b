// The whole fixed tick (every stage, no render) of a crowd in extreme emotion: N characters from the
// plugin, each in full fear, sadness or anger in turn (so every fluid and blush path runs), timed at
// steady state after 20 s of the evening. Args: the NPC count, and whether far characters get the
// far level of detail (components/detail.hpp: the 8 nearest the camera keep full detail).
//
// Counters: ms_per_tick (the reported time), one <stage>_ms per stage (clocked around each stage of
// the schedule), particles, kib_per_npc (what one character's components hold: its Face, skin
// colour, wetness, emitters with their bead fields, its particles).
#include <benchmark/benchmark.h>

#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <components/detail.hpp>
#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/fluid_emitter.hpp>
#include <components/particle.hpp>
#include <components/skin_color.hpp>
#include <components/wetness.hpp>
#include <xf/assets/loader.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/plugin/extreme_face.hpp>

namespace {

using namespace xf;
using Clock = std::chrono::steady_clock;

const std::shared_ptr<const FaceMesh>& ict_head() {
  static const std::shared_ptr<const FaceMesh> head = [] {
    LoadResult r = load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
    return std::shared_ptr<const FaceMesh>(std::move(r.face));
  }();
  return head;
}

// Time spent in each stage of a schedule: a clock system after every stage (and one before the
// first) writes how long the stage before it took.
struct StageClocks {
  std::vector<std::string> names;
  std::vector<double> total_s;
  Clock::time_point last{};

  void install(Schedule& schedule) {
    names = schedule.stage_names();
    std::erase(names, std::string(stage::render));
    total_s.assign(names.size(), 0.0);
    schedule.add_stage_before(names.front(), "clock_start");
    schedule.add_system("clock_start", "clock_start", [this](World&) { last = Clock::now(); });
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string marker = "clock_after_" + names[i];
      schedule.add_stage_after(names[i], marker);
      schedule.add_system(marker, marker, [this, i](World&) {
        const Clock::time_point now = Clock::now();
        total_s[i] += std::chrono::duration<double>(now - last).count();
        last = now;
      });
    }
  }
};

struct Crowd {
  World world;
  Schedule schedule;
  StageClocks clocks;
  std::vector<Entity> npcs;

  Crowd(int count, bool far_detail) {
    install_extreme_face(world, schedule, {.seed = 11, .threads = 2});
    const FaceMeshId mesh = add_face_mesh(world, ict_head());
    constexpr std::array<EmotionKind, 3> moods{EmotionKind::fear, EmotionKind::sadness, EmotionKind::anger};
    for (int k = 0; k < count; ++k) {
      // Rows of 8 heads, 0.5 m apart, each row 1 m further from a camera at the origin.
      CharacterOptions options;
      options.face_to_world[3] =
          glm::vec4(0.5f * static_cast<float>(k % 8) - 1.75f, 0.0f, -1.0f - 1.0f * static_cast<float>(k / 8), 1.0f);
      const Entity npc = spawn_character(world, mesh, options);
      world.get<Emotion>(npc)[moods[static_cast<std::size_t>(k) % moods.size()]] = 1.0f;
      if (far_detail && k >= 8) world.get<Detail>(npc).level = DetailLevel::far;
      npcs.push_back(npc);
    }
    clocks.install(schedule);
  }
};

std::size_t npc_bytes(const World& world, Entity npc) {
  std::size_t bytes = 0;
  const Face& f = world.get<Face>(npc);
  bytes += (f.positions.capacity() + f.normals.capacity() + f.previous_positions.capacity()) * sizeof(glm::vec3) +
           f.morph_weights.capacity() * sizeof(float);
  if (const SkinColor* c = world.try_get<SkinColor>(npc))
    bytes += c->linear_rgb.capacity() * sizeof(glm::vec3) + c->blood.capacity() * sizeof(glm::vec2);
  if (const Wetness* w = world.try_get<Wetness>(npc)) bytes += w->value.capacity() * sizeof(float);
  world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
    if (em.face != npc) return;
    bytes += sizeof(FluidEmitter) + em.bead_volumes.capacity() * sizeof(float) +
             em.pore_triangles.capacity() * sizeof(std::uint32_t) +
             em.pore_barycentrics.capacity() * sizeof(glm::vec2) + em.bead_pairs.capacity() * sizeof(em.bead_pairs[0]) +
             em.bead_pair_distances.capacity() * sizeof(float);
  });
  world.view<const Particle>().each([&](const Particle& p) { bytes += p.face == npc ? sizeof(Particle) : 0; });
  return bytes;
}

void BM_WholeTick(benchmark::State& state) {
  if (!ict_head()) {
    state.SkipWithError("ICT head did not load");
    return;
  }
  const auto count = static_cast<int>(state.range(0));
  auto crowd = std::make_unique<Crowd>(count, state.range(1) != 0);
  const auto warm_up = static_cast<int>(20.0f / clock(crowd->world).dt());
  for (int t = 0; t < warm_up; ++t) crowd->schedule.run_tick(crowd->world);
  std::fill(crowd->clocks.total_s.begin(), crowd->clocks.total_s.end(), 0.0);
  for (auto _ : state) crowd->schedule.run_tick(crowd->world);
  const auto ticks = static_cast<double>(state.iterations());
  for (std::size_t i = 0; i < crowd->clocks.names.size(); ++i)
    state.counters[crowd->clocks.names[i] + "_ms"] = 1e3 * crowd->clocks.total_s[i] / ticks;
  state.counters["particles"] = static_cast<double>(crowd->world.storage<Particle>().size());
  std::size_t bytes = 0;
  for (Entity npc : crowd->npcs) bytes += npc_bytes(crowd->world, npc);
  state.counters["kib_per_npc"] = static_cast<double>(bytes) / 1024.0 / count;
  state.counters["ms_per_tick"] =
      benchmark::Counter(1e-3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
// A fixed stretch of 2 s after the warm-up, so every run times the same part of the evening.
BENCHMARK(BM_WholeTick)
    ->Args({1, 0})
    ->Args({8, 0})
    ->Args({16, 1})
    ->Args({32, 1})
    ->Args({64, 1})
    ->Args({64, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(120);

}  // namespace

BENCHMARK_MAIN();
