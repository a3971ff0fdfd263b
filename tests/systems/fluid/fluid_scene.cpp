#include "fluid_scene.hpp"
#include <components/face.hpp>

#include <xf/fluid/sph.hpp>
#include <xf/math/rng.hpp>
#include <xf/surface/geometry.hpp>

namespace xf::test {

FluidScene::FluidScene(const FluidSettings& settings, unsigned threads, std::uint64_t seed) {
  install_core(world, seed);
  world.set_resource<FaceLibrary>("face_library", {}, Persistence::transient);
  world.register_component<Emotion>("Emotion");
  world.register_component<Face>("Face");
  install_fluid(world, schedule, settings, threads);
  mesh = ict_head();
  if (!mesh) return;
  const FaceMeshId id = world.resource<FaceLibrary>().add(mesh);
  face = world.create();
  Face f = make_face(*mesh, id);
  f.previous_positions = f.positions;
  world.add<Face>(face, std::move(f));
  world.add<Emotion>(face, Emotion{});
  schedule.add_system(stage::expression, "test_face_animation", [this](World& w) {
    Face& fc = w.get<Face>(face);
    fc.previous_positions = fc.positions;
    if (!animation) return;
    const std::vector<float> weights = animation(clock(w).tick);
    fc.morph_weights = weights;
    apply_morph_targets(*mesh, weights, fc.positions);
    compute_normals(*mesh, fc.positions, fc.normals);
    ++fc.revision;
  });
}

void FluidScene::tick(int count) {
  for (int i = 0; i < count; ++i) run_fixed_tick(world, schedule);
}

Entity FluidScene::add(Particle p) {
  const FluidSettings& s = world.resource<FluidSettings>();
  p.mass = fluid::mass_for_lattice(s.rest_density, s.spacing, s.support_radius);
  p.density = s.rest_density;
  p.lifetime = 1000.0f;
  p.face = face;
  const Entity e = world.create();
  world.add<Particle>(e, p);
  world.resource<FluidStats>().emitted += 1;  // counted like an emission, so the balance holds
  return e;
}

Entity FluidScene::place(std::uint32_t t, glm::vec2 bc) {
  Particle p;
  p.triangle = t;
  p.barycentric = bc;
  p.position = surface::point_on(*mesh, face_component().positions, t, bc);
  return add(p);
}

Entity FluidScene::release(glm::vec3 position, glm::vec3 velocity) {
  Particle p;
  p.position = position;
  p.velocity = velocity;
  p.state = ParticleState::free_fall;
  return add(p);
}

std::vector<Entity> FluidScene::place_drop(glm::vec3 centre, int count) {
  std::vector<Entity> out;
  const auto& pos = face_component().positions;
  Pcg32 rng = Pcg32::seeded(99);
  for (int i = 0; i < count; ++i) {
    // Points within ~1.5 mm of the centre, snapped to the skin by the walk.
    const float ox = rng.uniform(-1.5e-3f, 1.5e-3f), oy = rng.uniform(-1.5e-3f, 1.5e-3f),
                oz = rng.uniform(-1.5e-3f, 1.5e-3f);
    const glm::vec3 off(ox, oy, oz);
    const std::uint32_t start = nearest_skin_triangle(*mesh, pos, centre);
    const surface::WalkResult w = surface::walk(*mesh, pos, start, centre + off);
    out.push_back(place(w.triangle, w.barycentric));
  }
  return out;
}

Entity FluidScene::add_emitter(const FluidEmitter& emitter) {
  const Entity e = world.create();
  world.add<FluidEmitter>(e, emitter);
  return e;
}

}  // namespace xf::test
