// The fluid stages on the real ICT head: drops run downhill and stay on the skin, tears leave the
// left eye down the left cheek, drops stay on a moving face and drip from the chin, dropping sweat
// lands on the face below its pores (test_face_collision.cpp has the collision itself); particle
// counts balance, the cap holds, and runs are deterministic (twice, snapshot/restore, 1 vs 2 threads).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <components/sanitize.hpp>
#include <components/wetness.hpp>
#include <systems/fluid/scratch.hpp>
#include <xf/ecs/workers.hpp>
#include <xf/emission/emitter.hpp>
#include <xf/math/rng.hpp>
#include <xf/surface/geometry.hpp>

#include "fluid_scene.hpp"

namespace {

using namespace xf;
using xf::test::FluidScene;

#define REQUIRE_HEAD(scene)                                                          \
  do {                                                                               \
    std::string why;                                                                 \
    if (!xf::test::ict_head(&why)) GTEST_FAIL() << "ICT head did not load: " << why; \
  } while (0)

std::vector<const Particle*> particles_of(const World& w) {
  std::vector<const Particle*> out;
  for (const Particle& p : w.storage<Particle>().values()) out.push_back(&p);
  return out;
}

bool on_skin(const Particle& p) { return p.state != ParticleState::free_fall; }

// Largest |distance| of on-skin particles to the skin (brute force, every skin triangle), and the
// most negative signed distance (inside the head), over at most `sample` particles.
struct SkinCheck {
  float max_distance = 0.0f, most_inside = 0.0f;
  int checked = 0;
};
SkinCheck check_skin(const FluidScene& s, std::size_t sample = 40) {
  SkinCheck c;
  const auto& pos = s.face_component().positions;
  const auto all = particles_of(s.world);
  std::size_t seen = 0;
  for (const Particle* p : all) {
    if (!on_skin(*p)) continue;
    if (seen++ % std::max<std::size_t>(1, all.size() / sample) != 0) continue;
    const float d = xf::test::signed_distance_to_skin(*s.mesh, pos, p->position);
    c.max_distance = std::max(c.max_distance, std::abs(d));
    c.most_inside = std::min(c.most_inside, d);
    ++c.checked;
  }
  return c;
}

TEST(FluidFace, DropOnTheForeheadRunsDownhillAndStaysOnTheSkin) {
  REQUIRE_HEAD();
  FluidScene s;
  const glm::vec3 centre = xf::test::region_centre(*s.mesh, region_names::forehead_middle);
  ASSERT_TRUE(std::isfinite(centre.x));
  const auto drop = s.place_drop(centre, 24);
  auto mean_height = [&] {
    double y = 0.0;
    int n = 0;
    for (Entity e : drop)
      if (const Particle* p = s.world.try_get<Particle>(e)) {
        y += p->position.y;
        ++n;
      }
    return n > 0 ? y / n : 0.0;
  };
  const double start = mean_height();
  float worst = 0.0f;
  for (int second = 0; second < 4; ++second) {
    s.tick(15);
    const SkinCheck c = check_skin(s);
    worst = std::max(worst, c.max_distance);
    EXPECT_GE(c.most_inside, -0.5e-3f);
  }
  const double end = mean_height();
  EXPECT_LT(end, start - 3e-3) << "the drop should have run at least 3 mm down";
  EXPECT_LE(worst, 0.5e-3f);
  EXPECT_EQ(s.world.resource<FluidStats>().ever_inside, 0u);
}

// Wetness: a drop running down the forehead wets the skin it crosses (a value per vertex of the
// face, none far from its path); once the drop is gone the skin dries with its e-folding time, and
// it ends exactly dry (0) instead of lingering in ever smaller floats.
TEST(FluidFace, ARunningDropWetsTheSkinItCrossesAndTheSkinDries) {
  REQUIRE_HEAD();
  FluidScene s;
  const glm::vec3 centre = xf::test::region_centre(*s.mesh, region_names::forehead_middle);
  const auto drop = s.place_drop(centre, 24);
  std::vector<glm::vec3> path;  // where the drop's particles were, tick by tick
  for (int t = 0; t < 60; ++t) {
    s.tick();
    for (Entity e : drop)
      if (const Particle* p = s.world.try_get<Particle>(e)) path.push_back(p->position);
  }
  const Wetness* wet = s.world.try_get<Wetness>(s.face);
  ASSERT_NE(wet, nullptr);
  const auto& pos = s.face_component().positions;
  ASSERT_EQ(wet->value.size(), pos.size());
  std::size_t wet_vertices = 0;
  for (std::size_t v = 0; v < pos.size(); ++v) {
    if (wet->value[v] == 0.0f) continue;
    ++wet_vertices;
    EXPECT_LE(wet->value[v], 1.0f);
    float nearest = 1e9f;  // to the path (a wet vertex is a corner of a triangle a particle ran on)
    for (const glm::vec3& q : path) nearest = std::min(nearest, glm::length(pos[v] - q));
    EXPECT_LT(nearest, 0.01f) << "vertex " << v << " wet far from the drop's path";
  }
  EXPECT_GT(wet_vertices, 10u);

  for (Entity e : drop) s.world.destroy(e);
  const std::vector<float> before = wet->value;
  const Wetness& w = s.world.get<Wetness>(s.face);
  s.tick(60);  // one second without drops
  const float keep = std::exp(-1.0f / w.drying_time);
  for (std::size_t v = 0; v < pos.size(); ++v)
    if (before[v] * keep >= 10.0f * Wetness::dry_below) {  // (below that, the last tick may round it to 0)
      EXPECT_NEAR(w.value[v], before[v] * keep, 1e-4f * before[v]) << "vertex " << v;
    }
  s.world.get<Wetness>(s.face).drying_time = 0.05f;
  s.tick(60);  // a second at 20 e-foldings: 2e-9 of what was left
  EXPECT_TRUE(std::all_of(w.value.begin(), w.value.end(), [](float v) { return v == 0.0f; }));
}

TEST(FluidFace, TearsFromTheLeftEyeRunDownTheLeftCheek) {
  REQUIRE_HEAD();
  FluidScene s;
  FluidEmitter tears = make_tear_emitter(s.face, FaceSide::left);
  tears.manual_drive = 1.0f;
  tears.rise_time = 0.2f;
  s.add_emitter(tears);
  s.tick(60 * 5);
  // The lowest point of the left lower-lid margin at rest.
  float lid_bottom = 1e9f;
  for (const FaceRegion& r : s.mesh->regions)
    if (r.name == region_names::lower_lid_margin_left)
      for (std::uint32_t v : r.vertices) lid_bottom = std::min(lid_bottom, s.mesh->rest_positions[v].y);
  ASSERT_LT(lid_bottom, 1e8f);
  int below_left = 0, right = 0, total = 0;
  for (const Particle* p : particles_of(s.world)) {
    ++total;
    if (p->position.y < lid_bottom - 5e-3f && p->position.x > 0.0f) ++below_left;
    if (p->position.x < 0.0f) ++right;
    if (on_skin(*p)) {
      EXPECT_TRUE(surface::walkable(*s.mesh, p->triangle)) << "a tear on a non-skin triangle";
    }
  }
  const FluidStats& st = s.world.resource<FluidStats>();
  std::string left;
  for (std::size_t i = 0; i < st.left_region_names.size(); ++i)
    left += st.left_region_names[i] + "=" + std::to_string(st.left_region_counts[i]) + " ";
  SCOPED_TRACE("emitted " + std::to_string(st.emitted) + " alive " + std::to_string(total) + " detached " +
               std::to_string(st.detached) + " left: " + left);
  EXPECT_GT(st.emitted, 20u);
  EXPECT_GT(below_left, 5) << "tears should run below the lid on the character's left (+X)";
  EXPECT_EQ(right, 0);
  const SkinCheck c = check_skin(s);
  EXPECT_LE(c.max_distance, 0.5e-3f);
  EXPECT_GE(c.most_inside, -0.5e-3f);
}

TEST(FluidFace, DropsStayOnAMovingFace) {
  REQUIRE_HEAD();
  FluidScene s;
  ASSERT_TRUE(s.mesh->find_morph_target("jawOpen") && s.mesh->find_morph_target("browInnerUp_L"));
  const auto* mesh = s.mesh.get();
  s.animation = [mesh](std::uint64_t tick) {
    const float t = static_cast<float>(tick) / 60.0f;
    const float w = 0.5f - 0.5f * std::cos(t * 2.0f);  // opens and closes over ~3 s
    return xf::test::morph(*mesh, {{"jawOpen", w}, {"browInnerUp_L", w}, {"browInnerUp_R", w}});
  };
  FluidEmitter sweat = make_sweat_emitter(s.face, SweatPattern::forehead);
  sweat.manual_drive = 1.0f;
  sweat.rise_time = 0.2f;
  s.add_emitter(sweat);
  FluidEmitter tears = make_tear_emitter(s.face, FaceSide::right);
  tears.manual_drive = 1.0f;
  s.add_emitter(tears);
  // Drops on the chin ride the jaw.
  s.place_drop(xf::test::region_centre(*s.mesh, region_names::chin), 10);
  for (int k = 0; k < 8; ++k) {
    s.tick(30);
    const SkinCheck c = check_skin(s, 30);
    EXPECT_GT(c.checked, 0);
    EXPECT_LE(c.max_distance, 0.5e-3f) << "after " << (k + 1) * 30 << " ticks";
    EXPECT_GE(c.most_inside, -0.5e-3f);
  }
  EXPECT_EQ(s.world.resource<FluidStats>().ever_inside, 0u);
}

TEST(FluidFace, DropsFallFromTheChin) {
  REQUIRE_HEAD();
  FluidScene s;
  FluidEmitter chin = make_sweat_emitter(s.face);
  chin.region = std::string(region_names::chin);
  chin.manual_drive = 1.0f;
  chin.rise_time = 0.1f;
  s.add_emitter(chin);
  s.tick(60 * 6);
  const FluidStats& st = s.world.resource<FluidStats>();
  EXPECT_GT(st.detached, 0u);
  std::uint64_t chin_or_jaw = 0;
  for (std::size_t i = 0; i < st.left_region_names.size(); ++i)
    if (st.left_region_names[i] == region_names::chin || st.left_region_names[i] == region_names::jaw_line)
      chin_or_jaw += st.left_region_counts[i];
  EXPECT_GT(chin_or_jaw, 0u);
  EXPECT_GT(st.removed_below, 0u) << "dripped drops fall below the head and are removed";
}

TEST(FluidFace, CountsBalanceAndTheCapHolds) {
  REQUIRE_HEAD();
  FluidSettings settings;
  settings.max_particles = 20;
  FluidScene s(settings);
  FluidEmitter sweat = make_sweat_emitter(s.face);
  sweat.manual_drive = 1.0f;
  sweat.rise_time = 0.1f;
  sweat.lifetime = 1.0f;  // removals by lifetime too
  s.add_emitter(sweat);
  for (int k = 0; k < 180; ++k) {
    s.tick();
    const FluidStats& st = s.world.resource<FluidStats>();
    const std::size_t alive = s.world.storage<Particle>().size();
    ASSERT_LE(alive, 20u);
    ASSERT_EQ(st.emitted, alive + st.removed) << "tick " << k;
  }
  const FluidStats& st = s.world.resource<FluidStats>();
  EXPECT_GT(st.refused_by_cap, 0u);
  EXPECT_GT(st.removed_lifetime, 0u);
  EXPECT_EQ(st.removed, st.removed_lifetime + st.removed_below + st.removed_invalid + st.removed_absorbed);
}

TEST(FluidFace, PerFaceCapHoldsBelowTheWorldCap) {
  REQUIRE_HEAD();
  FluidSettings settings;
  settings.max_particles = 1000;
  settings.max_particles_per_face = 15;
  FluidScene s(settings);
  FluidEmitter sweat = make_sweat_emitter(s.face);
  sweat.manual_drive = 1.0f;
  sweat.rise_time = 0.1f;
  s.add_emitter(sweat);
  std::size_t most = 0;
  for (int k = 0; k < 120; ++k) {
    s.tick();
    most = std::max(most, s.world.storage<Particle>().size());
    ASSERT_LE(s.world.storage<Particle>().size(), 15u) << "tick " << k;
  }
  EXPECT_EQ(most, 15u) << "the face reached its own cap";
  EXPECT_GT(s.world.resource<FluidStats>().refused_by_cap, 0u);
}

TEST(FluidFace, ArousalDrivesEmissionWithALag) {
  REQUIRE_HEAD();
  FluidScene s;
  const Entity em = s.add_emitter(make_sweat_emitter(s.face));
  s.world.get<Emotion>(s.face)[EmotionKind::fear] = 0.4f;  // below the sweat threshold
  s.tick(120);
  EXPECT_EQ(s.world.get<FluidEmitter>(em).emitted, 0u);
  s.world.get<Emotion>(s.face)[EmotionKind::fear] = 1.0f;
  s.tick(30);
  const float early = s.world.get<FluidEmitter>(em).drive;
  s.tick(300);
  const float later = s.world.get<FluidEmitter>(em).drive;
  EXPECT_GT(early, 0.0f);
  EXPECT_LT(early, 0.3f) << "sweat takes seconds to build";
  EXPECT_GT(later, 0.6f);
  EXPECT_GT(s.world.get<FluidEmitter>(em).emitted, 0u);
  s.world.get<Emotion>(s.face)[EmotionKind::fear] = 0.0f;
  s.tick(60);
  EXPECT_GT(s.world.get<FluidEmitter>(em).drive, 0.5f * later) << "and longer to go";
}

// Seed 001's dropping sweat leaves the pores falling, not on the skin; the face below the pores is
// still in the way: the drops land on it (and run from there) rather than pass through.
TEST(FluidFace, DroppingSweatFallsFromThePoresAndLandsOnTheFaceBelow) {
  REQUIRE_HEAD();
  FluidScene s;
  FluidEmitter sweat = make_sweat_emitter(s.face, SweatPattern::sides);
  sweat.mode = EmitMode::dropping;
  sweat.rate = 30.0f;  // the rate this was written for (the default is now 90 µL/s; see the note of issue 23)
  sweat.manual_drive = 1.0f;
  sweat.rise_time = 0.1f;
  s.add_emitter(sweat);
  float pores_bottom = 1e9f;
  for (std::string_view name : {region_names::forehead_left, region_names::forehead_right})
    for (std::uint32_t v : s.mesh->find_region(name)->vertices)
      pores_bottom = std::min(pores_bottom, s.mesh->rest_positions[v].y);
  int falling = 0;
  for (int k = 0; k < 150; ++k) {
    s.tick();
    for (const Particle* p : particles_of(s.world)) {
      if ((p->flags & particle_flag_dropping) == 0) continue;
      ++falling;
      EXPECT_FALSE(on_skin(*p)) << "a dropping-mode drop is off the skin until it lands (then it is an ordinary drop)";
    }
  }
  EXPECT_GT(falling, 0);
  const FluidStats& st = s.world.resource<FluidStats>();
  EXPECT_GT(st.landed, 0u);
  EXPECT_EQ(st.ever_inside, 0u);
  const SkinCheck c = check_skin(s);
  EXPECT_GT(c.checked, 0);
  EXPECT_GE(c.most_inside, -0.1e-3f);
  int below_pores = 0;
  for (const Particle* p : particles_of(s.world)) {
    if (on_skin(*p)) below_pores += p->position.y < pores_bottom ? 1 : 0;
  }
  EXPECT_GT(below_pores, 0);
}

// A busy scene for the determinism tests: sweat and both tears on a moving face.
std::unique_ptr<FluidScene> busy_scene(unsigned threads) {
  auto s = std::make_unique<FluidScene>(FluidSettings{}, threads, 77);
  const auto* mesh = s->mesh.get();
  s->animation = [mesh](std::uint64_t tick) {
    const float w = 0.5f - 0.5f * std::cos(static_cast<float>(tick) / 30.0f);
    return xf::test::morph(*mesh, {{"jawOpen", w}, {"browInnerUp_L", w}, {"browInnerUp_R", w}});
  };
  s->world.get<Emotion>(s->face)[EmotionKind::fear] = 1.0f;
  s->world.get<Emotion>(s->face)[EmotionKind::sadness] = 1.0f;
  s->add_emitter(make_sweat_emitter(s->face, SweatPattern::sides_middle));
  s->add_emitter(make_tear_emitter(s->face, FaceSide::left));
  s->add_emitter(make_tear_emitter(s->face, FaceSide::right));
  return s;
}

// Every FluidEmitter field a game might fill with NaN, an infinity or an out-of-range value (rates,
// times, thresholds, drive, pores naming triangles that do not exist), and the face's emotion:
// after some ticks the emitter, the emotion and every particle are finite and in range.
TEST(FluidFace, HostileEmitterAndEmotionValuesAreClampedBeforeTheyReachTheState) {
  REQUIRE_HEAD();
  const float inf = std::numeric_limits<float>::infinity();
  for (const float bad : {std::nanf(""), inf, -inf, -3.0f, 1e30f}) {
    FluidScene s;
    FluidEmitter em = make_sweat_emitter(s.face);
    em.manual_drive = 1.0f;
    em.rise_time = 0.0f;  // full drive at once
    const Entity e = s.add_emitter(em);
    s.tick(20);  // pores sampled, particles out
    FluidEmitter& h = s.world.get<FluidEmitter>(e);
    for (float* f : {&h.rate, &h.rate_exponent, &h.lifetime, &h.fade_out, &h.rise_time, &h.fall_time, &h.drive, &h.owed,
                     &h.initial_velocity.x, &h.initial_velocity.y, &h.initial_velocity.z})
      *f = bad;
    for (float& t : h.threshold) t = bad;
    h.manual_drive = bad;
    h.pore_count = std::numeric_limits<std::uint32_t>::max();
    ASSERT_FALSE(h.pore_triangles.empty());
    h.pore_triangles[0] = std::numeric_limits<std::uint32_t>::max();
    for (float& x : s.world.get<Emotion>(s.face).intensity) x = bad;
    s.tick(20);
    const FluidEmitter& g = s.world.get<FluidEmitter>(e);
    for (float f : {g.rate, g.rate_exponent, g.lifetime, g.fade_out, g.rise_time, g.fall_time, g.owed})
      EXPECT_TRUE(std::isfinite(f) && f >= 0.0f) << bad << ": " << f;
    EXPECT_TRUE(g.drive >= 0.0f && g.drive <= 1.0f) << bad << ": " << g.drive;
    EXPECT_TRUE(g.manual_drive >= -1.0f && g.manual_drive <= 1.0f) << bad << ": " << g.manual_drive;
    for (float t : g.threshold) EXPECT_TRUE(std::isfinite(t)) << bad;
    EXPECT_TRUE(std::isfinite(g.initial_velocity.x + g.initial_velocity.y + g.initial_velocity.z)) << bad;
    EXPECT_LE(g.pore_count, max_emitter_pores);
    EXPECT_EQ(g.pore_triangles.size(), g.pore_barycentrics.size());
    for (std::uint32_t t : g.pore_triangles) EXPECT_LT(t, s.mesh->triangles.size());
    for (float x : s.world.get<Emotion>(s.face).intensity) EXPECT_TRUE(x >= 0.0f && x <= 1.0f) << bad << ": " << x;
    for (const Particle* p : particles_of(s.world)) {
      ASSERT_TRUE(std::isfinite(p->position.x + p->position.y + p->position.z)) << bad;
      ASSERT_TRUE(std::isfinite(p->velocity.x + p->velocity.y + p->velocity.z)) << bad;
      ASSERT_TRUE(std::isfinite(p->lifetime) && std::isfinite(p->density)) << bad;
      ASSERT_LT(p->triangle, s.mesh->triangles.size());
    }
  }
}

TEST(FluidFace, TwoRunsHashTheSame) {
  REQUIRE_HEAD();
  auto a = busy_scene(1), b = busy_scene(1);
  a->tick(240);
  b->tick(240);
  EXPECT_GT(a->world.storage<Particle>().size(), 10u);
  EXPECT_EQ(a->world.hash_state(), b->world.hash_state());
}

TEST(FluidFace, TwoThreadsHashTheSameAsOne) {
  REQUIRE_HEAD();
  auto a = busy_scene(1), b = busy_scene(2);
  a->tick(240);
  b->tick(240);
  EXPECT_EQ(a->world.hash_state(), b->world.hash_state());
}

// Another face of the scene's mesh standing `x` metres beside the first, crying hard from one eye.
Entity add_crying_face(FluidScene& s, float x, FaceSide side) {
  Face face = s.world.get<Face>(s.face);
  face.face_to_world[3] = glm::vec4(x, 0.0f, 0.0f, 1.0f);
  const Entity f = s.world.create();
  s.world.add<Face>(f, std::move(face));
  FluidEmitter tears = make_tear_emitter(f, side);
  tears.manual_drive = 1.0f;
  tears.rise_time = 0.05f;
  tears.rate = 200.0f;  // crying hard: enough particles for drops to meet
  s.add_emitter(tears);
  return f;
}

// The busy scene with a second face beside the first (same mesh), crying hard.
std::pair<std::unique_ptr<FluidScene>, Entity> two_face_scene(unsigned threads) {
  auto s = busy_scene(threads);
  const Entity f = add_crying_face(*s, 0.4f, FaceSide::left);
  return std::pair{std::move(s), f};
}

// With several faces the SPH stage hands whole faces to the threads (sph_step_system.cpp): the
// hash must not depend on that either.
TEST(FluidFace, TwoFacesOnTwoThreadsHashTheSameAsOnOne) {
  REQUIRE_HEAD();
  auto [a, second_a] = two_face_scene(1);
  auto [b, second_b] = two_face_scene(2);
  a->tick(240);
  b->tick(240);
  std::size_t on_first = 0, on_second = 0;
  for (const Particle& p : a->world.storage<Particle>().values()) {
    on_first += p.face == a->face ? 1 : 0;
    on_second += p.face == second_a ? 1 : 0;
  }
  EXPECT_GT(on_first, 10u);
  EXPECT_GT(on_second, 10u);
  EXPECT_EQ(second_a, second_b);
  EXPECT_EQ(a->world.hash_state(), b->world.hash_state());
}

// The golden state hash of the two-face scene after 4 s (240 ticks) on 2 threads: emission, SPH,
// drops landing and detaching, the surface walk, wetness, removals, all in one number. A change
// that is meant to leave the fluid's results alone (speed, memory) must leave it alone; one that
// means to change them updates it and says why in its commit. (GCC 12, Debian 12; every copy of
// the SPH hot loops gives the same bits.)
// 0xaffb1eda36773f12 -> 0x38ffad77d9e3c648: FluidEmitter lists its bead fields (bead_pores,
// bead_volumes, bead_pairs, bead_pair_distances) in the hash; the scene's emitters are in surface mode, so with those
// fields left out the state still hashes to the old value (checked when the fields were added).
// 0x38ffad77d9e3c648 -> 0xdcae9badc371823e: FluidEmitter gains `swept` (beads taken up by drops) and the
// sweat emitters' default rate goes from 30 to 90 µL/s.
TEST(FluidFace, TwoFaceSceneMatchesTheGoldenHash) {
  REQUIRE_HEAD();
  constexpr std::uint64_t golden = 0xdcae9badc371823eULL;
  auto [s, second] = two_face_scene(2);
  s->tick(240);
  EXPECT_GT(s->world.storage<Particle>().size(), 100u);
  EXPECT_EQ(s->world.hash_state(), golden) << std::hex << s->world.hash_state();
}

// The SPH stage keeps the Particle storage grouped by face (xf::surface::sort_by_face): each face's
// particles one run, the runs by ascending face, every particle still found through its entity.
// Three faces, the storage first shuffled (interleaved runs of all three, so particles travel in
// chains between the faces' ranges); a storage already grouped is left exactly as it is.
TEST(FluidFace, SphStageGroupsTheStorageByFaceAndLeavesAGroupedOneAlone) {
  REQUIRE_HEAD();
  auto [s, second] = two_face_scene(2);
  (void)add_crying_face(*s, 0.8f, FaceSide::right);
  s->tick(240);
  s->world.apply_commands();
  auto& storage = s->world.storage<Particle>();
  const auto n = static_cast<std::uint32_t>(storage.size());
  Pcg32 rng = Pcg32::seeded(9);
  for (std::uint32_t i = n; i > 1; --i) storage.swap_dense(i - 1, rng.below(i));  // Fisher–Yates
  std::map<Entity, std::vector<Entity>> by_face;                                  // each face's particles, as a set
  std::size_t runs = 1;
  for (std::size_t i = 0; i < storage.size(); ++i) {
    by_face[storage.values()[i].face].push_back(storage.entities()[i]);
    runs += i > 0 && storage.values()[i].face != storage.values()[i - 1].face ? 1 : 0;
  }
  ASSERT_EQ(by_face.size(), 3u);
  for (const auto& [face, members] : by_face) ASSERT_GT(members.size(), 10u);
  ASSERT_GT(runs, 20u) << "the shuffle should have interleaved the faces";
  sph_step_system(s->world);
  ASSERT_EQ(storage.size(), n);
  EXPECT_TRUE(s->world.resource<FluidScratch>().grouping.grouped);
  std::size_t at = 0;
  for (auto& [face, members] : by_face) {  // ascending face entity
    std::vector<Entity> run(storage.entities().begin() + static_cast<std::ptrdiff_t>(at),
                            storage.entities().begin() + static_cast<std::ptrdiff_t>(at + members.size()));
    for (std::size_t i = at; i < at + members.size(); ++i)
      EXPECT_EQ(storage.values()[i].face, face) << "position " << i;
    std::sort(run.begin(), run.end());
    std::sort(members.begin(), members.end());
    EXPECT_EQ(run, members);
    at += members.size();
  }
  for (std::size_t i = 0; i < storage.size(); ++i)
    EXPECT_EQ(&storage.values()[i], &s->world.get<Particle>(storage.entities()[i])) << "lookups follow the move";
  const std::vector<Entity> grouped = storage.entities();
  sph_step_system(s->world);
  EXPECT_EQ(storage.entities(), grouped);
}

// A game may give the Particle storage to an owning group of its own; the SPH stage then leaves
// its order alone and works through an index of each face's particles instead: the same results
// on 1 and 2 threads, the counts balanced, nothing moved by the stage.
struct GameTag {
  int v = 0;
};
constexpr auto xf_fields(const GameTag*) { return std::tuple{&GameTag::v}; }

TEST(FluidFace, AParticleStorageAnOwningGroupKeepsInOrderIsLeftInItsOrder) {
  REQUIRE_HEAD();
  std::uint64_t hashes[2] = {};
  for (unsigned threads : {1u, 2u}) {
    auto [s, second] = two_face_scene(threads);
    s->world.register_component<GameTag>("GameTag");
    (void)s->world.group<Particle, GameTag>();
    s->tick(240);
    s->world.apply_commands();
    const auto& storage = s->world.storage<Particle>();
    ASSERT_NE(storage.owner_group, nullptr);
    ASSERT_GT(storage.size(), 100u);
    const FluidStats& st = s->world.resource<FluidStats>();
    EXPECT_EQ(st.emitted, storage.size() + st.removed);
    // Emission interleaves the faces and nothing groups them: the stage has to use the index.
    bool mixed = false;
    for (std::size_t i = 1; i < storage.size(); ++i)
      mixed = mixed || storage.values()[i].face < storage.values()[i - 1].face;
    ASSERT_TRUE(mixed);
    const std::vector<Entity> before = storage.entities();
    sph_step_system(s->world);
    EXPECT_FALSE(s->world.resource<FluidScratch>().grouping.grouped);
    EXPECT_EQ(storage.entities(), before);
    hashes[threads - 1] = s->world.hash_state();
  }
  EXPECT_EQ(hashes[0], hashes[1]);
}

// The stages hand their faces to the world's worker threads: the pool install_fluid makes (the
// expression stage shares it), or the one a game installs afterwards, from the next tick on.
TEST(FluidFace, TheStagesRunOnTheWorldsWorkerThreads) {
  REQUIRE_HEAD();
  auto scene = two_face_scene(3);
  FluidScene& s = *scene.first;
  ASSERT_NE(workers(s.world), nullptr);
  EXPECT_EQ(workers(s.world)->threads(), 3u);
  s.tick(30);
  EXPECT_EQ(s.world.resource<FluidScratch>().per_thread.size(), 3u) << "a working set per worker thread";
  install_workers(s.world, 4);
  s.tick(1);
  EXPECT_EQ(s.world.resource<FluidScratch>().per_thread.size(), 4u);
}

// install_fluid with no thread count keeps the pool a game installed (and makes one of 2 threads
// when there is none); with a count, the world's pool has that many.
TEST(FluidFace, InstallFluidKeepsTheWorldsWorkersUnlessGivenACount) {
  World world;
  Schedule schedule;
  install_core(world, 1);
  jobs::WorkerPool& game_pool = install_workers(world, 3);
  install_fluid(world, schedule);
  EXPECT_EQ(workers(world), &game_pool);
  World other;
  Schedule other_schedule;
  install_core(other, 1);
  install_fluid(other, other_schedule);
  ASSERT_NE(workers(other), nullptr);
  EXPECT_EQ(workers(other)->threads(), 2u);
  World counted;
  Schedule counted_schedule;
  install_core(counted, 1);
  install_workers(counted, 3);
  install_fluid(counted, counted_schedule, FluidSettings{}, 4);
  EXPECT_EQ(workers(counted)->threads(), 4u);
}

// Sweat in bead mode, full fear: beads grow at every pore, the fast glands' beads run; the bead
// field is state like the particles (same hash on 1 and 2 threads, and after a snapshot replay).
std::unique_ptr<FluidScene> bead_scene(unsigned threads) {
  auto s = std::make_unique<FluidScene>(FluidSettings{}, threads, 91);
  s->world.get<Emotion>(s->face)[EmotionKind::fear] = 1.0f;
  FluidEmitter sweat = make_sweat_emitter(s->face);
  sweat.mode = EmitMode::beads;
  sweat.rise_time = 0.5f;
  s->add_emitter(sweat);
  return s;
}

TEST(FluidFace, BeadFieldGrowsHandsOverAndIsDeterministic) {
  REQUIRE_HEAD();
  auto a = bead_scene(1), b = bead_scene(2);
  a->tick(900);
  b->tick(900);
  double in_beads = 0.0;
  std::size_t beads = 0;
  a->world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
    ASSERT_EQ(em.bead_volumes.size(), em.pore_triangles.size());
    for (float v : em.bead_volumes) in_beads += v, beads += v > 0.0f;
  });
  EXPECT_GT(beads, 1000u) << "beads at the pores";
  EXPECT_GT(in_beads, 50e-9) << "tens of µL on the skin";
  EXPECT_GT(a->world.storage<Particle>().size(), 5u) << "the biggest beads ran as particles";
  EXPECT_EQ(a->world.hash_state(), b->world.hash_state());
  const auto snap = a->world.snapshot();
  a->tick(60);
  auto c = bead_scene(1);
  c->world.restore(snap);
  c->tick(60);
  EXPECT_EQ(c->world.hash_state(), a->world.hash_state());
}

// The golden state hash of the bead scene after 15 s (900 ticks) on 2 threads: the bead field's
// secretion, coalescence, hand-overs and the drops sweeping up beads, with the SPH and the surface
// walk they feed. Like the two-face golden, a change meant to leave the results alone leaves it alone.
TEST(FluidFace, BeadSceneMatchesTheGoldenHash) {
  REQUIRE_HEAD();
  constexpr std::uint64_t golden = 0x31ed7fb040ec85f6ULL;
  auto s = bead_scene(2);
  s->tick(900);
  EXPECT_GT(s->world.storage<Particle>().size(), 5u);
  EXPECT_EQ(s->world.hash_state(), golden) << std::hex << s->world.hash_state();
}

// A bead field a game filled with absurd values (beads of infinite, huge or NaN volume, swept
// volume to match, particles with NaN velocities): the drops' sweeping joins a bounded number of
// particles a tick, within the caps, and nothing non-finite reaches the state.
TEST(FluidFace, HostileBeadVolumesSweptByDropsStayBoundedAndFinite) {
  REQUIRE_HEAD();
  const float inf = std::numeric_limits<float>::infinity();
  for (const float bad : {inf, 1e30f, 1e-3f, std::nanf("")}) {
    auto s = bead_scene(2);
    s->tick(900);  // beads grown, drops on the skin
    ASSERT_GT(s->world.storage<Particle>().size(), 3u);
    s->world.view<FluidEmitter>().each([&](FluidEmitter& em) {
      for (std::size_t i = 0; i < em.bead_volumes.size(); i += 3) em.bead_volumes[i] = bad;
      em.swept = bad;
    });
    s->world.view<Particle>().each([&](Particle& p) { p.velocity.x = std::nanf(""); });
    const std::size_t before = s->world.storage<Particle>().size();
    s->tick();
    EXPECT_LE(s->world.storage<Particle>().size(), before + 64 + 4 * 1800) << bad << ": joins and hand-overs bounded";
    s->tick(30);
    EXPECT_LE(s->world.storage<Particle>().size(), FluidSettings{}.max_particles_per_face) << bad;
    s->world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
      EXPECT_TRUE(std::isfinite(em.swept) && em.swept >= 0.0f) << bad;
      for (float v : em.bead_volumes) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f) << bad;
    });
    for (const Particle* p : particles_of(s->world)) {
      ASSERT_TRUE(std::isfinite(p->position.x + p->position.y + p->position.z)) << bad;
      ASSERT_TRUE(std::isfinite(p->velocity.x + p->velocity.y + p->velocity.z)) << bad;
    }
  }
}

// Drops on the skin take up the beads they touch, and what they take joins them as particles: each
// tick, the sweat in the beads, not yet a particle (`swept`) and emitted as particles grows by what
// the pores secreted less what the beads evaporated. Volumes in µL.
TEST(FluidFace, RunningDropsSweepUpBeadsConservingVolume) {
  REQUIRE_HEAD();
  auto s = bead_scene(2);
  const auto held = [&](double& beads, double& swept, double& emitted, float& drive, float& rate) {
    s->world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
      beads = 0.0;
      for (float v : em.bead_volumes) beads += double(v) * 1e9;
      swept = em.swept;
      emitted = static_cast<double>(em.emitted);  // 1 µL particles
      drive = em.drive;
      rate = em.rate;
    });
  };
  const double dt = 1.0 / 60.0, kept = std::exp(-dt / emission::bead_evaporation_s);
  double beads0 = 0.0, swept0 = 0.0, emitted0 = 0.0;
  float drive = 0.0f, rate = 0.0f;
  held(beads0, swept0, emitted0, drive, rate);
  int ticks_with_joins = 0;
  double ever_swept = 0.0;
  for (int t = 0; t < 1200; ++t) {
    s->tick();
    double beads1 = 0.0, swept1 = 0.0, emitted1 = 0.0;
    held(beads1, swept1, emitted1, drive, rate);
    const double secreted = double(rate) * std::pow(double(drive), 1.5) * dt;
    const double evaporated = (1.0 - kept) * beads0;  // at most: swept beads no longer evaporate
    const double change = (beads1 + swept1 + emitted1) - (beads0 + swept0 + emitted0);
    ASSERT_NEAR(change, secreted - evaporated, 1e-3 + 1e-6 * beads0) << "tick " << t;
    const auto new_particles = static_cast<std::uint64_t>(emitted1 - emitted0);
    ticks_with_joins += new_particles % emission::bead_run_particles != 0 ? 1 : 0;
    ever_swept = std::max(ever_swept, swept1);
    beads0 = beads1, swept0 = swept1, emitted0 = emitted1;
  }
  EXPECT_GT(ticks_with_joins, 5) << "drops grew by the beads they swept, not only by whole hand-overs";
  EXPECT_GT(ever_swept, 0.0);
  EXPECT_EQ(s->world.resource<FluidStats>().ever_inside, 0u);
}

TEST(FluidFace, SnapshotRestoreReplaysIdentically) {
  REQUIRE_HEAD();
  auto a = busy_scene(1);
  a->tick(150);
  const auto snap = a->world.snapshot();
  a->tick(90);
  const std::uint64_t reference = a->world.hash_state();
  auto b = busy_scene(1);
  b->tick(5);  // diverged on purpose before restoring
  b->world.restore(snap);
  b->tick(90);
  EXPECT_EQ(b->world.hash_state(), reference);
}

}  // namespace
