// The expression stage in a world: registration, deformation, determinism, snapshot/replay.
#include <gtest/gtest.h>

#include <cstring>

#include <components/au_pose.hpp>
#include <components/emotion.hpp>
#include <components/face.hpp>
#include <systems/expression/expression_system.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/workers.hpp>

#include "ict.hpp"

namespace xf {
namespace {

struct Scene {
  World world;
  Schedule schedule;
  Entity a, b;

  // threads > 0: the world gets worker threads (the faces deform on them).
  explicit Scene(std::uint32_t rate = 60, unsigned threads = 0) {
    install_core(world, 1234, FixedClock::with_rate(rate));
    if (threads > 0) install_workers(world, threads);
    world.set_resource<FaceLibrary>("face_library", {}, Persistence::transient);
    install_expression(world, schedule);
    const auto mesh = facs::test::ict_head();
    const FaceMeshId id = world.resource<FaceLibrary>().add(mesh);
    a = world.create();
    b = world.create();
    for (Entity e : {a, b}) {
      world.add<Face>(e, make_face(*mesh, id));
      world.add<Emotion>(e);
      world.add<AuPose>(e);
    }
    world.get<AuPose>(b).family = "seed";
  }
  // A scripted afternoon: a scare, relief, a joke, bad news.
  void script(std::uint64_t tick) {
    auto& ea = world.get<Emotion>(a);
    auto& eb = world.get<Emotion>(b);
    if (tick == 5) ea[EmotionKind::fear] = 0.9f;
    if (tick == 40) ea[EmotionKind::fear] = 0.0f;
    if (tick == 45) eb[EmotionKind::happiness] = 1.0f;
    if (tick == 80) {
      eb[EmotionKind::happiness] = 0.2f;
      eb[EmotionKind::sadness] = 0.8f;
    }
    if (tick == 100) facs::set_au(world.get<AuPose>(a), "12R", 0.6f);
  }
  void run(std::uint64_t ticks) {
    for (std::uint64_t i = 0; i < ticks; ++i) {
      script(clock(world).tick);
      run_fixed_tick(world, schedule);
    }
  }
};

TEST(ExpressionSystem, InstallsIntoTheExpressionStage) {
  Scene s;
  EXPECT_EQ(s.schedule.system_names(stage::expression), std::vector<std::string>{"expression"});
  EXPECT_TRUE(s.world.is_registered<AuPose>());
  EXPECT_TRUE(s.world.has_resource<facs::FacsLibrary>());
  World bare;
  Schedule sched;
  EXPECT_THROW(install_expression(bare, sched), std::logic_error) << "needs the clock and RNG";
}

TEST(ExpressionSystem, DeformsTheFaceAndKeepsPreviousPositions) {
  Scene s;
  s.run(10);
  const Face& f = s.world.get<Face>(s.a);
  const FaceMesh& mesh = s.world.resource<FaceLibrary>().get(f.mesh);
  EXPECT_GT(f.revision, 0u);
  EXPECT_EQ(f.morph_weights.size(), mesh.morph_targets.size());
  EXPECT_GT(facs::au_intensity(s.world.get<AuPose>(s.a), facs::au_index("AU1")), 0.0f);
  bool moved = false, prev_differs = false;
  for (std::size_t v = 0; v < mesh.rest_positions.size(); ++v) {
    moved = moved || f.positions[v] != mesh.rest_positions[v];
    prev_differs = prev_differs || f.previous_positions[v] != f.positions[v];
  }
  EXPECT_TRUE(moved);
  EXPECT_TRUE(prev_differs) << "mid-onset: last tick's positions differ from this tick's";
  // At apex nothing moves: previous catches up and revision stops.
  s.run(60);
  const std::uint64_t rev = f.revision;
  s.run(2);
  EXPECT_EQ(f.revision, rev) << "a held expression (blink aside) does not bump the revision";
}

void expect_matches_fresh_full_deform(Scene& s) {
  const Face& f = s.world.get<Face>(s.a);
  const FaceMesh& mesh = s.world.resource<FaceLibrary>().get(f.mesh);
  const facs::FaceRig rig = facs::FaceRig::build(mesh, s.world.resource<facs::FacsLibrary>());
  Face fresh = make_face(mesh, f.mesh);
  facs::DeformState st;
  facs::pose_face(mesh, rig, st, s.world.get<AuPose>(s.a).intensity, fresh, true);
  ASSERT_EQ(fresh.positions.size(), f.positions.size());
  EXPECT_EQ(std::memcmp(fresh.positions.data(), f.positions.data(), f.positions.size() * sizeof(glm::vec3)), 0);
  EXPECT_EQ(std::memcmp(fresh.normals.data(), f.normals.data(), f.normals.size() * sizeof(glm::vec3)), 0);
}

TEST(ExpressionSystem, IncrementalDeformationMatchesAFreshFullDeformation) {
  Scene s;
  s.run(20);  // mid-onset of the fear: most targets change every tick (the dense path)
  expect_matches_fresh_full_deform(s);
  s.run(85);  // tick 105: the fear is gone and only the hand-set 12R is rising (the sparse path)
  EXPECT_GT(facs::au_intensity(s.world.get<AuPose>(s.a), facs::au_index("AU12"), facs::Side::right), 0.0f);
  EXPECT_EQ(facs::au_intensity(s.world.get<AuPose>(s.a), facs::au_index("AU12"), facs::Side::left), 0.0f);
  expect_matches_fresh_full_deform(s);
}

TEST(ExpressionSystem, StateHashIsIdenticalAcrossTwoRuns) {
  Scene one, two;
  one.run(130);
  two.run(130);
  EXPECT_EQ(one.world.hash_state(), two.world.hash_state());
  Scene other;
  other.world.resource<Pcg32>() = Pcg32::seeded(999);
  other.run(130);
  EXPECT_NE(one.world.hash_state(), other.world.hash_state()) << "the blink schedule depends on the seed";
}

// The faces deform on the world's worker threads, each on its own: the same state, bit for bit, as
// with no pool, for any thread count (the poses, which draw from the world RNG, step in order first).
TEST(ExpressionSystem, FacesDeformOnTheWorldsWorkersWithTheSameBitsForAnyThreadCount) {
  Scene serial;
  serial.run(130);
  const Face& reference = serial.world.get<Face>(serial.b);
  for (const unsigned threads : {1u, 2u, 3u}) {
    Scene s(60, threads);
    s.run(130);
    EXPECT_EQ(s.world.hash_state(), serial.world.hash_state()) << threads;
    const Face& f = s.world.get<Face>(s.b);
    ASSERT_EQ(f.positions.size(), reference.positions.size());
    EXPECT_EQ(std::memcmp(f.positions.data(), reference.positions.data(), f.positions.size() * sizeof(glm::vec3)), 0)
        << threads;
    EXPECT_EQ(std::memcmp(f.previous_positions.data(), reference.previous_positions.data(),
                          f.previous_positions.size() * sizeof(glm::vec3)),
              0)
        << threads;
  }
}

TEST(ExpressionSystem, SnapshotRestoreReplayGivesTheSameHash) {
  Scene s;
  s.run(50);
  const auto snap = s.world.snapshot();
  s.run(60);
  const std::uint64_t reference = s.world.hash_state();
  s.world.restore(snap);
  s.run(60);
  EXPECT_EQ(s.world.hash_state(), reference);
}

}  // namespace
}  // namespace xf
