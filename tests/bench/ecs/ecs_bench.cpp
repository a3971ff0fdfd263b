// ECS benchmarks (issue 2). Run: build/release/tests/bench/ecs/xf_bench_ecs
// Storage is reserved up front and warmed before timing: first-touch page faults on these machines
// cost ~10 µs per 4 KiB page and would otherwise dominate. Cold create/destroy is reported apart.
#include <benchmark/benchmark.h>

#include <vector>

#include "xf/ecs/world.hpp"

namespace {

struct Position {
  float x = 0, y = 0, z = 0;
};
struct Velocity {
  float x = 0, y = 0, z = 0;
};
struct Rare {
  float w = 0;
};
constexpr auto xf_fields(const Position*) { return std::tuple{&Position::x, &Position::y, &Position::z}; }
constexpr auto xf_fields(const Velocity*) { return std::tuple{&Velocity::x, &Velocity::y, &Velocity::z}; }
constexpr auto xf_fields(const Rare*) { return std::tuple{&Rare::w}; }

constexpr std::size_t n_entities = 1'000'000;
constexpr float dt = 1.0f / 60.0f;

void register_all(xf::World& w) {
  w.register_component<Position>("Position").reserve(n_entities);
  w.register_component<Velocity>("Velocity").reserve(n_entities);
  w.register_component<Rare>("Rare").reserve(n_entities);
  w.reserve_entities(n_entities);
}

void populate(xf::World& w, bool with_velocity, bool rare_10pct) {
  for (std::size_t i = 0; i < n_entities; ++i) {
    const auto e = w.create();
    w.add<Position>(e, float(i), 0.0f, 0.0f);
    if (with_velocity) w.add<Velocity>(e, 1.0f, 2.0f, 3.0f);
    if (rare_10pct && i % 10 == 0) w.add<Rare>(e, 1.0f);
  }
}

// Baseline: a plain std::vector loop over the same data, same process.
void BM_PlainVector_SingleComponent(benchmark::State& state) {
  std::vector<Position> p(n_entities);
  for (auto _ : state) {
    for (auto& x : p) x.x += dt;
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n_entities));
}
BENCHMARK(BM_PlainVector_SingleComponent)->Unit(benchmark::kMillisecond);

void BM_View_SingleComponent(benchmark::State& state) {
  xf::World w;
  register_all(w);
  populate(w, false, false);
  auto view = w.view<Position>();
  for (auto _ : state) {
    view.each([](Position& p) { p.x += dt; });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n_entities));
}
BENCHMARK(BM_View_SingleComponent)->Unit(benchmark::kMillisecond);

void BM_PlainVector_PosVel(benchmark::State& state) {
  std::vector<Position> p(n_entities);
  std::vector<Velocity> v(n_entities, Velocity{1, 2, 3});
  for (auto _ : state) {
    for (std::size_t i = 0; i < n_entities; ++i) {
      p[i].x += v[i].x * dt;
      p[i].y += v[i].y * dt;
      p[i].z += v[i].z * dt;
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n_entities));
}
BENCHMARK(BM_PlainVector_PosVel)->Unit(benchmark::kMillisecond);

void BM_View_PosVel(benchmark::State& state) {
  xf::World w;
  register_all(w);
  populate(w, true, false);
  auto view = w.view<Position, const Velocity>();
  for (auto _ : state) {
    view.each([](Position& p, const Velocity& v) {
      p.x += v.x * dt;
      p.y += v.y * dt;
      p.z += v.z * dt;
    });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n_entities));
}
BENCHMARK(BM_View_PosVel)->Unit(benchmark::kMillisecond);

void BM_OwningGroup_PosVel(benchmark::State& state) {
  xf::World w;
  register_all(w);
  auto group = w.group<Position, Velocity>();
  populate(w, true, false);
  for (auto _ : state) {
    group.each([](Position& p, Velocity& v) {
      p.x += v.x * dt;
      p.y += v.y * dt;
      p.z += v.z * dt;
    });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n_entities));
}
BENCHMARK(BM_OwningGroup_PosVel)->Unit(benchmark::kMillisecond);

// Three components, one of them on 10% of the entities: the view drives from the small storage.
void BM_View_ThreeComponents_OneOn10Percent(benchmark::State& state) {
  xf::World w;
  register_all(w);
  populate(w, true, true);
  auto view = w.view<Position, const Velocity, const Rare>();
  for (auto _ : state) {
    view.each([](Position& p, const Velocity& v, const Rare& r) { p.x += v.x * r.w * dt; });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n_entities / 10));
  state.counters["entities_visited"] = static_cast<double>(n_entities / 10);
}
BENCHMARK(BM_View_ThreeComponents_OneOn10Percent)->Unit(benchmark::kMillisecond);

// Create + destroy pairs. Cold: a fresh world each iteration (ids and pages new). Warm: ids
// recycled from the free list, pages already touched.
void BM_CreateDestroy_Cold(benchmark::State& state) {
  constexpr std::size_t batch = 100'000;
  for (auto _ : state) {
    state.PauseTiming();
    auto w = std::make_unique<xf::World>();
    w->register_component<Position>("Position");
    std::vector<xf::Entity> es(batch);
    state.ResumeTiming();
    for (auto& e : es) {
      e = w->create();
      w->add<Position>(e);
    }
    for (auto e : es) w->destroy(e);
    state.PauseTiming();
    w.reset();
    state.ResumeTiming();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * batch));
}
BENCHMARK(BM_CreateDestroy_Cold)->Unit(benchmark::kMillisecond);

void BM_CreateDestroy_Warm(benchmark::State& state) {
  constexpr std::size_t batch = 100'000;
  xf::World w;
  w.register_component<Position>("Position").reserve(batch);
  w.reserve_entities(batch);
  std::vector<xf::Entity> es(batch);
  for (auto& e : es) e = w.create();  // touch the pages once
  for (auto e : es) w.destroy(e);
  for (auto _ : state) {
    for (auto& e : es) {
      e = w.create();
      w.add<Position>(e);
    }
    for (auto e : es) w.destroy(e);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * batch));
}
BENCHMARK(BM_CreateDestroy_Warm)->Unit(benchmark::kMillisecond);

// Bare entity create + destroy pairs (no components), the figure EnTT's ~48 ns is quoted for.
void BM_CreateDestroy_Warm_NoComponents(benchmark::State& state) {
  xf::World w;
  w.register_component<Position>("Position");
  w.reserve_entities(1024);
  for (auto _ : state) {
    const auto e = w.create();
    benchmark::DoNotOptimize(e);
    w.destroy(e);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_CreateDestroy_Warm_NoComponents);

}  // namespace

BENCHMARK_MAIN();
