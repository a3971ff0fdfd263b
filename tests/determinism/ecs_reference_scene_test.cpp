// The ECS determinism promise, tested the way Box2D and Jolt test theirs: a reference scene hashed
// after N ticks against a constant kept here, two worlds in lockstep, and snapshot → restore →
// replay equal to the uninterrupted run.
#include <gtest/gtest.h>

#include <cmath>

#include "xf/ecs/clock.hpp"
#include "xf/ecs/schedule.hpp"
#include "xf/ecs/world.hpp"
#include "xf/math/rng.hpp"

namespace {

struct Body {
  glm::vec3 position{0.0f};
  glm::vec3 velocity{0.0f};
};
struct Spawner {
  float period_s = 0.1f;
  float countdown_s = 0.0f;
  std::uint32_t spawned = 0;
};
struct Lifetime {
  float remaining_s = 1.0f;
};
constexpr auto xf_fields(const Body*) { return std::tuple{&Body::position, &Body::velocity}; }
constexpr auto xf_fields(const Spawner*) {
  return std::tuple{&Spawner::period_s, &Spawner::countdown_s, &Spawner::spawned};
}
constexpr auto xf_fields(const Lifetime*) { return std::tuple{&Lifetime::remaining_s}; }

void spawn_system(xf::World& w) {
  const float dt = xf::clock(w).dt();
  auto& rng = w.resource<xf::Pcg32>();
  w.view<Spawner, const Body>().each([&](Spawner& s, const Body& origin) {
    s.countdown_s -= dt;
    while (s.countdown_s <= 0.0f) {
      s.countdown_s += s.period_s;
      ++s.spawned;
      const xf::Entity e = w.commands().create();
      w.commands().add<Body>(e, Body{origin.position, {rng.uniform(-1, 1), rng.uniform(2, 4), rng.normal() * 0.3f}});
      w.commands().add<Lifetime>(e, Lifetime{rng.uniform(0.5f, 2.0f)});
    }
  });
}

void integrate_system(xf::World& w) {
  const float dt = xf::clock(w).dt();
  w.view<Body>().each([&](Body& b) {
    b.velocity += glm::vec3(0.0f, -9.81f, 0.0f) * dt;
    b.velocity *= std::exp(-0.1f * dt);  // air drag
    b.position += b.velocity * dt;
    if (b.position.y < 0.0f) {  // bounce on the floor
      b.position.y = -b.position.y;
      b.velocity.y = -0.6f * b.velocity.y;
    }
  });
}

void expire_system(xf::World& w) {
  const float dt = xf::clock(w).dt();
  w.view<Lifetime>().each([&](xf::Entity e, Lifetime& l) {
    l.remaining_s -= dt;
    if (l.remaining_s <= 0.0f) w.commands().destroy(e);
  });
}

struct Scene {
  xf::World world;
  xf::Schedule schedule;
  Scene() {
    xf::install_core(world, 2024);
    world.register_component<Body>("Body");
    world.register_component<Spawner>("Spawner");
    world.register_component<Lifetime>("Lifetime");
    schedule.add_system("gameplay", "spawn", &spawn_system);
    schedule.add_system("sph_step", "integrate", &integrate_system);
    schedule.add_system("blush", "expire", &expire_system);
    // A few hundred bodies: 200 static-start movers and 8 spawners emitting continuously.
    xf::Pcg32 layout = xf::Pcg32::seeded(99);
    for (int i = 0; i < 200; ++i) {
      const auto e = world.create();
      world.add<Body>(e, Body{{layout.uniform(-5, 5), layout.uniform(0, 3), layout.uniform(-5, 5)},
                              {layout.uniform(-1, 1), 0.0f, layout.uniform(-1, 1)}});
      if (i % 3 == 0) world.add<Lifetime>(e, Lifetime{layout.uniform(1.0f, 4.0f)});
    }
    for (int i = 0; i < 8; ++i) {
      const auto e = world.create();
      world.add<Body>(e, Body{{float(i), 1.0f, 0.0f}, {}});
      world.add<Spawner>(e, Spawner{0.05f + 0.01f * float(i), 0.0f, 0});
    }
  }
  void tick() { xf::run_fixed_tick(world, schedule); }
};

// Golden hash of the reference scene after 600 ticks (10 s at 60 Hz). If a deliberate change to the
// ECS or this scene changes it, update it in the same commit and say why.
constexpr std::uint64_t golden_hash_600 = 0xa42b63a6102f7101ULL;

}  // namespace

TEST(EcsDeterminism, ReferenceSceneMatchesGoldenHash) {
  Scene s;
  for (int i = 0; i < 600; ++i) s.tick();
  EXPECT_GT(s.world.alive_count(), 200u) << "spawners keep the scene busy";
  EXPECT_EQ(s.world.hash_state(), golden_hash_600) << std::hex << "actual 0x" << s.world.hash_state();
}

TEST(EcsDeterminism, TwoWorldsInLockstepAreEqualEveryTick) {
  Scene a, b;
  for (int i = 0; i < 300; ++i) {
    a.tick();
    b.tick();
    ASSERT_EQ(a.world.hash_state(), b.world.hash_state()) << "diverged at tick " << i;
  }
}

TEST(EcsDeterminism, SnapshotRestoreReplayEqualsUninterruptedRun) {
  Scene uninterrupted;
  for (int i = 0; i < 400; ++i) uninterrupted.tick();

  Scene first;
  for (int i = 0; i < 173; ++i) first.tick();
  const auto bytes = first.world.snapshot();

  Scene resumed;  // a fresh world with the same registrations
  resumed.world.restore(bytes);
  EXPECT_EQ(resumed.world.hash_state(), first.world.hash_state());
  for (int i = 173; i < 400; ++i) resumed.tick();
  EXPECT_EQ(resumed.world.hash_state(), uninterrupted.world.hash_state());
}

TEST(EcsDeterminism, HashSeesEveryKindOfStateChange) {
  Scene s;
  for (int i = 0; i < 10; ++i) s.tick();
  const auto base = s.world.hash_state();
  {
    Scene t;
    for (int i = 0; i < 10; ++i) t.tick();
    t.world.resource<xf::Pcg32>().next_u32();
    EXPECT_NE(t.world.hash_state(), base) << "RNG state is hashed";
  }
  {
    Scene t;
    for (int i = 0; i < 10; ++i) t.tick();
    ++xf::clock(t.world).tick;
    EXPECT_NE(t.world.hash_state(), base) << "tick count is hashed";
  }
  {
    Scene t;
    for (int i = 0; i < 10; ++i) t.tick();
    t.world.storage<Body>().values()[3].velocity.x =
        std::nextafter(t.world.storage<Body>().values()[3].velocity.x, 1e9f);
    EXPECT_NE(t.world.hash_state(), base) << "one ulp in one component field is seen";
  }
}
