// The expression stage in a world: registration, deformation, determinism, snapshot/replay.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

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

// Every Emotion and AuPose field a game might fill with NaN, an infinity or an out-of-range value:
// after a tick the pose, the emotion and the deformed face are finite and in range.
TEST(ExpressionSystem, HostileEmotionAndAuPoseValuesAreClampedBeforeTheyReachTheState) {
  const float inf = std::numeric_limits<float>::infinity();
  for (const float bad : {std::nanf(""), inf, -inf, -3.0f, 1e30f}) {
    Scene s;
    s.run(3);
    Emotion& emotion = s.world.get<Emotion>(s.a);
    for (float& e : emotion.intensity) e = bad;
    AuPose& pose = s.world.get<AuPose>(s.a);
    for (AuChannel& c : pose.channels) {
      c.from = c.target = c.value = c.duration_s = bad;
      c.start_ns = std::numeric_limits<std::int64_t>::min();
    }
    for (std::size_t i = 0; i < au_slot_count; ++i) {
      pose.intensity[i] = pose.manual[i] = bad;
      pose.manual_active[i] = static_cast<std::uint8_t>(i % 2 ? 1 : 200);
    }
    pose.manual_blend = static_cast<ManualBlend>(77);
    pose.emotion_gain = bad;
    pose.next_blink_ns = std::numeric_limits<std::int64_t>::min();
    pose.blink_start_ns = std::numeric_limits<std::int64_t>::min();
    s.run(5);
    for (float e : s.world.get<Emotion>(s.a).intensity) EXPECT_TRUE(e >= 0.0f && e <= 1.0f) << bad << ": " << e;
    const AuPose& p = s.world.get<AuPose>(s.a);
    for (const AuChannel& c : p.channels) {
      for (float f : {c.from, c.target, c.value}) EXPECT_TRUE(f >= 0.0f && f <= 1.0f) << bad << ": " << f;
      EXPECT_TRUE(std::isfinite(c.duration_s) && c.duration_s >= 0.0f) << bad;
      EXPECT_GE(c.start_ns, 0);
    }
    for (std::size_t i = 0; i < au_slot_count; ++i) {
      EXPECT_TRUE(p.intensity[i] >= 0.0f && p.intensity[i] <= 1.0f) << bad << ": " << p.intensity[i];
      EXPECT_TRUE(p.manual[i] >= 0.0f && p.manual[i] <= 1.0f) << bad << ": " << p.manual[i];
      EXPECT_LE(p.manual_active[i], 1u);
    }
    EXPECT_LE(p.manual_blend, ManualBlend::replace);
    EXPECT_TRUE(std::isfinite(p.emotion_gain) && p.emotion_gain >= 0.0f) << bad;
    EXPECT_GE(p.next_blink_ns, -1);
    EXPECT_GE(p.blink_start_ns, -1);
    const Face& f = s.world.get<Face>(s.a);
    for (float w : f.morph_weights) ASSERT_TRUE(std::isfinite(w)) << bad;
    for (const glm::vec3& v : f.positions)
      ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) << bad;
    for (const glm::vec3& n : f.normals)
      ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z)) << bad;
  }
}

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
