// Falling drops against the face through the fluid stages: a drop from under the nose lands on the
// upper lip; drops fired at the face land or are absorbed and never end up inside; one fired at the
// eye is absorbed; a drop from the chin with nothing below still falls and is removed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <systems/fluid/scratch.hpp>
#include <xf/surface/geometry.hpp>

#include "fluid_scene.hpp"

namespace {

using namespace xf;
using xf::test::FluidScene;
using xf::test::in_region;

#define REQUIRE_HEAD()                                                               \
  do {                                                                               \
    std::string why;                                                                 \
    if (!xf::test::ict_head(&why)) GTEST_FAIL() << "ICT head did not load: " << why; \
  } while (0)

TEST(FluidFaceCollision, DropReleasedUnderTheNoseLandsOnTheUpperLip) {
  REQUIRE_HEAD();
  FluidScene s;
  const auto& pos = s.face_component().positions;
  float tip_z = -1.0f, tip_y = 0.0f;
  for (std::uint32_t v : s.mesh->find_region(region_names::nose)->vertices)
    if (pos[v].z > tip_z) tip_z = pos[v].z, tip_y = pos[v].y;
  // Straight down through the nose, 14 mm behind its tip: the nose, out of its underside, then the
  // upper lip 1 cm below.
  const glm::vec3 down(0.0f, -1.0f, 0.0f);
  auto nose_top = xf::test::first_hit(*s.mesh, pos, glm::vec3(0.0f, tip_y + 0.05f, tip_z - 0.014f), down);
  ASSERT_TRUE(nose_top);
  auto underside = xf::test::first_hit(*s.mesh, pos, nose_top->point + down * 1e-5f, down);
  ASSERT_TRUE(underside);
  const glm::vec3 start = underside->point + down * 1e-3f;  // 1 mm under the nose
  const auto lip = xf::test::first_hit(*s.mesh, pos, start, down);
  ASSERT_TRUE(lip);
  ASSERT_TRUE(in_region(*s.mesh, lip->triangle, region_names::upper_lip)) << "the scene: the upper lip is below";
  ASSERT_GT(lip->t, 5e-3f);

  const Entity drop = s.release(start);
  bool landed = false;
  for (int k = 0; k < 30 && !landed; ++k) {
    s.tick();
    const Particle* p = s.world.try_get<Particle>(drop);
    ASSERT_NE(p, nullptr) << "removed at tick " << k;
    EXPECT_GE(p->position.y, lip->point.y - 1e-3f) << "fell past the lip at tick " << k;
    landed = p->state != ParticleState::free_fall;
  }
  ASSERT_TRUE(landed);
  const Particle& p = s.world.get<Particle>(drop);
  EXPECT_TRUE(in_region(*s.mesh, p.triangle, region_names::upper_lip));
  EXPECT_LT(glm::length(p.position - lip->point), 3e-3f);
  EXPECT_LT(std::abs(xf::test::signed_distance_to_skin(*s.mesh, pos, p.position)), 0.1e-3f);
  const FluidStats& st = s.world.resource<FluidStats>();
  EXPECT_EQ(st.landed, 1u);
  EXPECT_EQ(st.ever_inside, 0u);
}

// A volley at the whole face from in front, 4 m/s (6.7 cm per tick: many times a triangle), on a
// face opening its jaw: every drop lands or is absorbed, none ends inside or behind the head.
TEST(FluidFaceCollision, DropsFiredAtTheFaceNeverEndUpInside) {
  REQUIRE_HEAD();
  FluidScene s;
  const auto* mesh = s.mesh.get();
  s.animation = [mesh](std::uint64_t tick) {
    return xf::test::morph(*mesh, {{"jawOpen", std::min(1.0f, static_cast<float>(tick) / 30.0f)}});
  };
  int fired = 0;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 8; ++j, ++fired)
      s.release(glm::vec3(-0.048f + 0.012f * static_cast<float>(i), -0.07f + 0.022f * static_cast<float>(j), 0.25f),
                glm::vec3(0.0f, 0.0f, -4.0f));
  const FluidStats& st = s.world.resource<FluidStats>();
  for (int k = 0; k < 40; ++k) {
    s.tick();
    if (k % 4 != 3) continue;
    const auto& pos = s.face_component().positions;
    for (const Particle& p : s.world.storage<Particle>().values()) {
      SCOPED_TRACE("tick " + std::to_string(k));
      EXPECT_GT(p.position.z, 0.0f) << "behind the face: it passed through";
      EXPECT_GE(xf::test::signed_distance_to_skin(*s.mesh, pos, p.position), -0.1e-3f);
      if (p.state != ParticleState::free_fall) {
        EXPECT_TRUE(surface::walkable(*s.mesh, p.triangle));
      }
    }
    ASSERT_EQ(st.emitted, s.world.storage<Particle>().size() + st.removed);
  }
  EXPECT_GT(st.landed, 40u);
  EXPECT_GT(st.removed_absorbed, 0u) << "the volley crosses the eyes and the mouth";
  EXPECT_GE(st.landed + st.removed_absorbed, static_cast<std::uint64_t>(fired));
  EXPECT_EQ(st.ever_inside, 0u);
}

// The eye blocks like the skin but never holds a drop: one fired at the left cornea is taken in
// (the tear film) and removed, not left on the eyeball nor let into the socket.
TEST(FluidFaceCollision, DropFiredAtTheEyeIsAbsorbedNotLeftOnIt) {
  REQUIRE_HEAD();
  FluidScene s;
  const auto& pos = s.face_component().positions;
  glm::vec3 cornea(0.0f, 0.0f, -1.0f);  // the left eyeball's frontmost point
  for (std::uint32_t t = 0; t < s.mesh->triangles.size(); ++t)
    if (s.mesh->triangle_materials[t] == MaterialClass::eye)
      for (std::uint32_t v : s.mesh->triangles[t])
        if (pos[v].x > 0.0f && pos[v].z > cornea.z) cornea = pos[v];
  ASSERT_GT(cornea.z, 0.0f);
  const glm::vec3 start = cornea + glm::vec3(0.0f, 0.0f, 0.05f), velocity(0.0f, 0.0f, -2.0f);
  const auto first = xf::test::first_hit(*s.mesh, pos, start, glm::vec3(0.0f, 0.0f, -1.0f));
  ASSERT_TRUE(first);
  ASSERT_FALSE(surface::walkable(*s.mesh, first->triangle))
      << "the scene: the path meets the eye (or its lashes) first";
  const Entity drop = s.release(start, velocity);
  for (int k = 0; k < 20 && s.world.try_get<Particle>(drop) != nullptr; ++k) {
    s.tick();
    if (const Particle* p = s.world.try_get<Particle>(drop)) {
      EXPECT_EQ(p->state, ParticleState::free_fall) << "never standing on the eye";
      EXPECT_GT(p->position.z, first->point.z - 1e-4f) << "not past the eye's surface";
    }
  }
  EXPECT_EQ(s.world.try_get<Particle>(drop), nullptr);
  const FluidStats& st = s.world.resource<FluidStats>();
  EXPECT_EQ(st.removed_absorbed, 1u);
  EXPECT_EQ(st.landed, 0u);
  EXPECT_EQ(st.emitted, st.removed);
}

TEST(FluidFaceCollision, DropFromTheChinWithNothingBelowFallsAndIsRemoved) {
  REQUIRE_HEAD();
  FluidScene s;
  const auto& pos = s.face_component().positions;
  glm::vec3 low(0.0f, 1.0f, 0.0f);
  for (std::uint32_t v : s.mesh->find_region(region_names::chin)->vertices)
    if (pos[v].y < low.y) low = pos[v];
  const glm::vec3 start = low - glm::vec3(0.0f, 1e-3f, 0.0f);
  ASSERT_FALSE(xf::test::first_hit(*s.mesh, pos, start, glm::vec3(0.0f, -1.0f, 0.0f))) << "the scene: nothing below";
  const Entity drop = s.release(start);
  for (int k = 0; k < 60 && s.world.try_get<Particle>(drop) != nullptr; ++k) s.tick();
  EXPECT_EQ(s.world.try_get<Particle>(drop), nullptr);
  const FluidStats& st = s.world.resource<FluidStats>();
  EXPECT_EQ(st.removed_below, 1u);
  EXPECT_EQ(st.landed, 0u);
}

// The surface stage's removal floor (the face's lowest point along gravity) comes from the SPH
// stage's search (FaceLowestPoints) instead of a second pose of the collider, but only while the
// face is as the SPH stage saw it (its revision) and gravity points the same way. The SPH stage's
// value is altered here to tell the two apart: 1 m lower, it saves a drop that the true floor
// removes.
TEST(FluidFaceCollision, TheRemovalFloorIsTheSphStagesOnlyForTheSameFaceAndGravity) {
  REQUIRE_HEAD();
  enum class Between { nothing, face_moved, gravity_turned };
  for (const Between between : {Between::nothing, Between::face_moved, Between::gravity_turned}) {
    SCOPED_TRACE(static_cast<int>(between));
    FluidScene s;
    float lowest_y = 1.0f;
    for (const glm::vec3& v : s.face_component().positions) lowest_y = std::min(lowest_y, v.y);
    const float below = s.world.resource<FluidSettings>().remove_below + 0.01f;
    const Entity drop = s.release(glm::vec3(0.0f, lowest_y - below, 0.05f));
    sph_step_system(s.world);
    s.world.apply_commands();
    FaceLowestPoints& lowest = s.world.resource<FaceLowestPoints>();
    ASSERT_EQ(lowest.entries.size(), 1u) << "the SPH stage searched the lowest point";
    EXPECT_FLOAT_EQ(lowest.entries[0].lowest.height, -lowest_y);
    lowest.entries[0].lowest.height += 1.0f;
    if (between == Between::face_moved) ++s.world.get<Face>(s.face).revision;
    if (between == Between::gravity_turned) s.world.resource<FluidSettings>().gravity = glm::vec3(1e-3f, -9.81f, 0.0f);
    surface_constraint_system(s.world);
    s.world.apply_commands();
    EXPECT_EQ(s.world.try_get<Particle>(drop) == nullptr, between != Between::nothing)
        << "removed by the true floor unless the SPH stage's (altered) floor was used";
  }
}

}  // namespace
