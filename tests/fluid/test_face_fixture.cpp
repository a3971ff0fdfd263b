#include "test_face_fixture.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>

#include <systems/fluid/surface.hpp>
#include <xf/assets/loader.hpp>
#include <xf/math/rng.hpp>

namespace xf::test {

std::shared_ptr<const FaceMesh> ict_head(std::string* error) {
  static std::once_flag once;
  static std::shared_ptr<const FaceMesh> mesh;
  static std::string reason;
  std::call_once(once, [] {
    // XF_TEST_ASSETS_DIR in the environment overrides the build's path (a copied tree elsewhere).
    const char* env = std::getenv("XF_TEST_ASSETS_DIR");
    const std::string dir = env != nullptr ? env : XF_TEST_ASSETS_DIR;
    LoadResult r = load_face(dir + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
    mesh = r.face;
    if (!mesh) reason = r.error ? r.error->code + ": " + r.error->message : "unknown";
  });
  if (error != nullptr) *error = reason;
  return mesh;
}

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

std::uint32_t nearest_skin_triangle(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, glm::vec3 p) {
  std::uint32_t best = 0;
  float best_d = std::numeric_limits<float>::max();
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!surface::walkable(mesh, t)) continue;
    const auto& k = mesh.triangles[t];
    const glm::vec3 c = (positions[k[0]] + positions[k[1]] + positions[k[2]]) / 3.0f;
    const float d = glm::dot(c - p, c - p);
    if (d < best_d) {
      best_d = d;
      best = t;
    }
  }
  return best;
}

float signed_distance_to_skin(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, glm::vec3 p) {
  float best = std::numeric_limits<float>::max();
  std::uint32_t best_t = 0;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!surface::walkable(mesh, t)) continue;
    // The distance to the triangle's box first: a lower bound, so most triangles cost six compares.
    const auto& k = mesh.triangles[t];
    const glm::vec3 lo = glm::min(glm::min(positions[k[0]], positions[k[1]]), positions[k[2]]);
    const glm::vec3 hi = glm::max(glm::max(positions[k[0]], positions[k[1]]), positions[k[2]]);
    const glm::vec3 gap = glm::max(glm::max(lo - p, p - hi), glm::vec3(0.0f));
    if (glm::length(gap) >= best) continue;
    const float d = surface::distance_to_triangle(mesh, positions, t, p);
    if (d < best) {
      best = d;
      best_t = t;
    }
  }
  const auto& k = mesh.triangles[best_t];
  const glm::vec3 n = surface::triangle_normal(mesh, positions, best_t);
  return glm::dot(p - positions[k[0]], n) < 0.0f ? -best : best;
}

std::optional<RayHit> first_hit(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, glm::vec3 origin, glm::vec3 dir) {
  std::optional<RayHit> best;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& k = mesh.triangles[t];
    const glm::vec3 a = positions[k[0]], e1 = positions[k[1]] - a, e2 = positions[k[2]] - a;
    const glm::vec3 pv = glm::cross(dir, e2);
    const float det = glm::dot(e1, pv);
    if (det == 0.0f) continue;
    const glm::vec3 s = origin - a;
    const float u = glm::dot(s, pv) / det;
    const glm::vec3 q = glm::cross(s, e1);
    const float v = glm::dot(dir, q) / det;
    const float t_hit = glm::dot(e2, q) / det;
    if (u < 0.0f || v < 0.0f || u + v > 1.0f || !(t_hit > 0.0f)) continue;
    if (!best || t_hit < best->t) best = RayHit{t, t_hit, origin + t_hit * dir};
  }
  return best;
}

glm::vec3 region_centre(const FaceMesh& mesh, std::string_view name) {
  for (const FaceRegion& r : mesh.regions) {
    if (r.name != name) continue;
    glm::vec3 sum(0.0f);
    for (std::uint32_t v : r.vertices) sum += mesh.rest_positions[v];
    return r.vertices.empty() ? sum : sum / static_cast<float>(r.vertices.size());
  }
  return glm::vec3(std::numeric_limits<float>::quiet_NaN());
}

std::vector<float> morph(const FaceMesh& mesh, std::initializer_list<std::pair<std::string_view, float>> weights) {
  std::vector<float> w(mesh.morph_targets.size(), 0.0f);
  for (const auto& [name, value] : weights)
    if (auto i = mesh.find_morph_target(name)) w[*i] = value;
  return w;
}

}  // namespace xf::test
