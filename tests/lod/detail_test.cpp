// Level of detail (components/detail.hpp) on characters from the plugin: switching near ↔ far keeps
// the fluid volume, far faces deform and re-colour on their own ticks only, and a run with a camera
// path of switches is the same bits on 1 and 2 threads and after a snapshot replay.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include <components/detail.hpp>
#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/fluid_emitter.hpp>
#include <components/particle.hpp>
#include <components/skin_color.hpp>
#include <xf/assets/loader.hpp>

#include <xf/beads/bead_field.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/plugin/extreme_face.hpp>
#include "ict.hpp"

namespace xf {
namespace {

using xf::facs::test::ict_head;  // tests/facs/ict.hpp: loaded once per binary

// Two characters, one terrified and sweating, one sobbing; `threads` worker threads.
struct Crowd {
  World world;
  Schedule schedule;
  std::vector<Entity> npcs;

  explicit Crowd(unsigned threads) {
    install_extreme_face(world, schedule, {.seed = 5, .threads = threads});
    const FaceMeshId mesh = add_face_mesh(world, ict_head());
    for (int k = 0; k < 2; ++k) {
      CharacterOptions options;
      options.face_to_world[3] = glm::vec4(0.5f * static_cast<float>(k), 0.0f, 0.0f, 1.0f);
      npcs.push_back(spawn_character(world, mesh, options));
    }
    world.get<Emotion>(npcs[0])[EmotionKind::fear] = 1.0f;
    world.get<Emotion>(npcs[1])[EmotionKind::sadness] = 1.0f;
  }
  void ticks(int n) {
    for (int i = 0; i < n; ++i) run_fixed_tick(world, schedule);
  }
  void set(Entity npc, DetailLevel level) { world.get<Detail>(npc).level = level; }
  // Sweat and tears on this face (m³): its beads and its particles.
  [[nodiscard]] double fluid_volume(Entity npc) const {
    double v = 0.0;
    world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
      if (em.face == npc) v += beads::total_volume(em.bead_volumes);
    });
    world.view<const Particle>().each([&](const Particle& p) {
      if (p.face == npc) v += static_cast<double>(p.mass) / 1000.0;  // water, kg → m³
    });
    return v;
  }
};

// The switch's own effect: the same world run twice, switched in one and not in the other; right
// after the switching tick the fluid on each face differs by less than 1 %.
TEST(Detail, SwitchingEitherWayKeepsTheFluidVolumeWithinOnePercent) {
  ASSERT_TRUE(ict_head());
  Crowd switched(2), control(2);
  switched.ticks(600);  // 10 s: beads, running drops, tears
  control.ticks(600);
  // Switches every character of `switched` to `level`, runs both one tick, compares.
  const auto switch_and_compare = [&](DetailLevel level, const char* what) {
    for (Entity npc : switched.npcs) switched.set(npc, level);
    switched.ticks(1);
    control.ticks(1);
    for (Entity npc : switched.npcs) {
      const double kept = control.fluid_volume(npc);
      ASSERT_GT(kept, 0.0);
      EXPECT_NEAR(switched.fluid_volume(npc), kept, 0.01 * kept) << what << ", npc " << npc.index;
    }
  };
  switch_and_compare(DetailLevel::far, "near → far");
  // Both far for 2 s, then one comes near again.
  for (Entity npc : control.npcs) control.set(npc, DetailLevel::far);
  switched.ticks(120);
  control.ticks(120);
  switch_and_compare(DetailLevel::near, "far → near");
}

TEST(Detail, AFarFaceMakesNoNewParticlesAndKeepsItsSweatInTheBeads) {
  ASSERT_TRUE(ict_head());
  Crowd c(2);
  c.ticks(300);
  c.set(c.npcs[0], DetailLevel::far);
  std::uint64_t emitted_before = 0;
  c.world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
    if (em.face == c.npcs[0]) emitted_before += em.emitted;
  });
  const double beads_before = [&] {
    double v = 0.0;
    c.world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
      if (em.face == c.npcs[0]) v += beads::total_volume(em.bead_volumes);
    });
    return v;
  }();
  c.ticks(300);
  std::uint64_t emitted_after = 0;
  double beads_after = 0.0;
  c.world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
    if (em.face != c.npcs[0]) return;
    emitted_after += em.emitted;
    beads_after += beads::total_volume(em.bead_volumes);
  });
  EXPECT_EQ(emitted_after, emitted_before) << "no particles while far";
  EXPECT_GT(beads_after, beads_before) << "the secretion stays on the skin as beads";
}

TEST(Detail, AFarFaceDeformsAndIsRecolouredAtMostEveryFourthTick) {
  ASSERT_TRUE(ict_head());
  Crowd c(2);
  c.world.get<Emotion>(c.npcs[0])[EmotionKind::surprise] = 1.0f;  // the face keeps moving for a while
  c.world.get<Emotion>(c.npcs[0])[EmotionKind::anger] = 1.0f;     // and flushing
  c.set(c.npcs[0], DetailLevel::far);
  int deformed = 0, recoloured = 0;
  std::uint64_t revision = c.world.get<Face>(c.npcs[0]).revision;
  std::uint64_t colour = 0;
  c.ticks(1);
  colour = c.world.get<SkinColor>(c.npcs[0]).revision;
  for (int i = 0; i < 40; ++i) {
    c.ticks(1);
    const Face& f = c.world.get<Face>(c.npcs[0]);
    deformed += f.revision != revision;
    revision = f.revision;
    recoloured += c.world.get<SkinColor>(c.npcs[0]).revision != colour;
    colour = c.world.get<SkinColor>(c.npcs[0]).revision;
    EXPECT_EQ(f.previous_positions.size(), f.positions.size());
  }
  EXPECT_LE(deformed, 40 / static_cast<int>(far_update_stride));
  EXPECT_GT(deformed, 0);
  EXPECT_LE(recoloured, 40 / static_cast<int>(far_update_stride));
  EXPECT_GT(recoloured, 0);
}

// A camera path: the two characters go far and come back at different times.
void camera_path(Crowd& c) {
  for (int t = 0; t < 480; ++t) {
    if (t == 120) c.set(c.npcs[0], DetailLevel::far);
    if (t == 200) c.set(c.npcs[1], DetailLevel::far);
    if (t == 320) c.set(c.npcs[0], DetailLevel::near);
    if (t == 400) c.set(c.npcs[1], DetailLevel::near);
    c.ticks(1);
  }
}

TEST(Detail, ACameraPathOfSwitchesIsTheSameOnOneAndTwoThreadsAndAfterAReplay) {
  ASSERT_TRUE(ict_head());
  Crowd one(1), two(2);
  camera_path(one);
  camera_path(two);
  EXPECT_EQ(one.world.hash_state(), two.world.hash_state());

  Crowd first(2);
  for (int t = 0; t < 240; ++t) {
    if (t == 120) first.set(first.npcs[0], DetailLevel::far);
    if (t == 200) first.set(first.npcs[1], DetailLevel::far);
    first.ticks(1);
  }
  const auto bytes = first.world.snapshot();
  Crowd resumed(2);
  resumed.world.restore(bytes);
  for (int t = 240; t < 480; ++t) {
    if (t == 320) resumed.set(resumed.npcs[0], DetailLevel::near);
    if (t == 400) resumed.set(resumed.npcs[1], DetailLevel::near);
    resumed.ticks(1);
  }
  EXPECT_EQ(resumed.world.hash_state(), two.world.hash_state());
}

}  // namespace
}  // namespace xf
