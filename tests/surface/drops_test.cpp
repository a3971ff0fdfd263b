// The on-skin step and constraint (xf/surface/drops.hpp) on the ICT head, without a world: a drop on
// the forehead runs downhill and stays on the skin; a drop under the chin drips off and falls.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <xf/math/rng.hpp>
#include <xf/surface/drops.hpp>

#include "face_fixture.hpp"

namespace {

using namespace xf;

struct Drop {
  glm::vec3 position{0.0f}, velocity{0.0f};
  float density = 1000.0f, age = 0.0f, lifetime = 1000.0f;
  std::uint32_t triangle = 0;
  glm::vec2 barycentric{0.0f};
  surface::DropState state = surface::DropState::attached;
  std::uint8_t flags = 0;
};

struct StillFace {
  std::shared_ptr<const FaceMesh> mesh = test::ict_head();
  std::vector<float> weights;
  surface::FaceCollider collider;
  surface::PosedFace face;
  fluid::SphParams params;
  surface::ContactParams contact;
  surface::Workspace ws;
  std::vector<Drop> drops;

  StillFace() {
    if (!mesh) return;
    weights.assign(mesh->morph_targets.size(), 0.0f);
    collider = surface::FaceCollider::build(*mesh);
    face = {mesh.get(), &mesh->rest_positions, &mesh->rest_positions, &weights, &collider, {0.0f, -9.81f, 0.0f}};
    params.support_radius = 2.0e-3f;
    params.stiffness = 0.005f;
    params.viscosity = 0.02f;
    params.cohesion = 0.02f;
    params.particle_mass = fluid::mass_for_lattice(1000.0f, 1.0e-3f, 2.0e-3f);
    params.max_acceleration = 50.0f;
  }
  void place_drop(glm::vec3 centre, int count) {
    Pcg32 rng = Pcg32::seeded(3);
    const std::uint32_t start = test::nearest_skin_triangle(*mesh, mesh->rest_positions, centre);
    for (int i = 0; i < count; ++i) {
      const float ox = rng.uniform(-1.5e-3f, 1.5e-3f), oy = rng.uniform(-1.5e-3f, 1.5e-3f);
      const surface::WalkResult w = surface::walk(*mesh, mesh->rest_positions, start, centre + glm::vec3(ox, oy, 0.0f));
      Drop d;
      d.triangle = w.triangle;
      d.barycentric = w.barycentric;
      d.position = surface::point_on(*mesh, mesh->rest_positions, w.triangle, w.barycentric);
      drops.push_back(d);
    }
  }
  surface::ConstrainResult tick() {
    const surface::DropRange<Drop> range{drops.data(), nullptr, 0, static_cast<std::uint32_t>(drops.size())};
    surface::StepResult step;
    surface::step_drops(face, params, contact, 1.0f / 60.0f, ws, nullptr, range, step);
    surface::ConstrainResult out;
    surface::constrain_drops(face, contact, 1.0f / surface::self_density(params), 1.0f / 60.0f, nullptr, nullptr, 0.0f,
                             ws, range, out);
    return out;
  }
};

TEST(Drops, ADropOnTheForeheadRunsDownhillAndStaysOnTheSkin) {
  StillFace s;
  ASSERT_TRUE(s.mesh);
  s.place_drop(test::region_centre(*s.mesh, region_names::forehead_middle), 24);
  auto mean_y = [&] {
    double y = 0.0;
    for (const Drop& d : s.drops) y += d.position.y;
    return y / static_cast<double>(s.drops.size());
  };
  const double start = mean_y();
  for (int t = 0; t < 60; ++t) EXPECT_TRUE(s.tick().removals.empty());
  EXPECT_LT(mean_y(), start - 3e-3);
  for (const Drop& d : s.drops) {
    EXPECT_NE(d.state, surface::DropState::free_fall);
    EXPECT_TRUE(surface::walkable(*s.mesh, d.triangle));
    EXPECT_LE(std::abs(test::signed_distance_to_skin(*s.mesh, s.mesh->rest_positions, d.position)), 0.5e-3f);
    EXPECT_EQ(d.flags & surface::drop_flag::ever_inside, 0);
  }
}

TEST(Drops, ADropUnderTheChinDripsAndFalls) {
  StillFace s;
  ASSERT_TRUE(s.mesh);
  glm::vec3 low(0.0f, 1e9f, 0.0f);
  for (std::uint32_t v : s.mesh->find_region(region_names::chin)->vertices)
    if (s.mesh->rest_positions[v].y < low.y) low = s.mesh->rest_positions[v];
  s.place_drop(low, 8);
  std::uint64_t detached = 0;
  for (int t = 0; t < 30; ++t) detached += s.tick().detached;
  EXPECT_GT(detached, 0u);
  for (const Drop& d : s.drops)
    if (d.state == surface::DropState::free_fall) {
      EXPECT_LT(d.position.y, low.y + 1e-3f);
    }
}

}  // namespace
