// emit: each FluidEmitter follows its face's emotions with a lag and spawns particles — sweat at
// pores sampled over the forehead pattern's area, tears from the lacrimal lake along the lower lid
// margin and the inner eye corner — through the command buffer, with the world's RNG.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/sanitize.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/workers.hpp>
#include <xf/math/rng.hpp>

#include "systems/fluid/fluid.hpp"
#include "systems/fluid/surface.hpp"

namespace xf {

namespace {

const FaceRegion* region_named(const FaceMesh& mesh, std::string_view name) {
  for (const FaceRegion& r : mesh.regions)
    if (r.name == name) return &r;
  return nullptr;
}

// The regions an emitter draws from, with a weight each.
std::vector<std::pair<std::string_view, float>> source_regions(const FluidEmitter& em) {
  if (!em.region.empty()) return {{em.region, 1.0f}};
  if (em.kind == FluidKind::tears) {
    if (em.side == FaceSide::left)
      return {{region_names::lower_lid_margin_left, 1.0f}, {region_names::inner_eye_corner_left, 1.0f}};
    return {{region_names::lower_lid_margin_right, 1.0f}, {region_names::inner_eye_corner_right, 1.0f}};
  }
  switch (em.pattern) {
    case SweatPattern::sides:
      return {{region_names::forehead_left, 1.0f}, {region_names::forehead_right, 1.0f}};
    case SweatPattern::sides_middle:  // "a little bit in the middle": a quarter of the density
      return {{region_names::forehead_left, 1.0f}, {region_names::forehead_right, 1.0f},
              {region_names::forehead_middle, 0.25f}};
    case SweatPattern::forehead:
      break;
  }
  return {{region_names::forehead_left, 1.0f}, {region_names::forehead_middle, 1.0f}, {region_names::forehead_right, 1.0f}};
}

// Skin triangles of a region with their sampling weight (area × region weight). Thin regions (a lid
// margin) may list no whole triangle: then the skin triangles around its vertices are used.
void region_triangles(const FaceMesh& mesh, const Face& face, const FaceRegion& r, float weight,
                      std::vector<std::uint32_t>& tris, std::vector<double>& weights) {
  auto push = [&](std::uint32_t t, float w) {
    if (!surface::walkable(mesh, t)) return;
    const auto& k = mesh.triangles[t];
    const float area = 0.5f * glm::length(glm::cross(face.positions[k[1]] - face.positions[k[0]],
                                                     face.positions[k[2]] - face.positions[k[0]]));
    tris.push_back(t);
    weights.push_back(double(area) * w * weight);
  };
  if (!r.triangles.empty()) {
    for (std::uint32_t t : r.triangles) push(t, 1.0f);
    return;
  }
  for (std::size_t i = 0; i < r.vertices.size(); ++i)
    for (const std::uint32_t t : mesh.topology.triangles_around(r.vertices[i])) push(t, r.weights[i]);
}

// Samples the emitter's pores (sweat) or lacrimal sources (tears): `count` points over the regions'
// area, uniformly in area (Turk 1990's square-root rule inside a triangle).
bool sample_sources(const FaceMesh& mesh, const Face& face, FluidEmitter& em, Pcg32& rng) {
  std::vector<std::uint32_t> tris;
  std::vector<double> weights;
  for (const auto& [name, w] : source_regions(em))
    if (const FaceRegion* r = region_named(mesh, name)) region_triangles(mesh, face, *r, w, tris, weights);
  if (tris.empty()) return false;
  std::vector<double> cumulative(weights.size());
  double total = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) cumulative[i] = total += weights[i];
  if (!(total > 0.0)) return false;
  const std::uint32_t count = em.kind == FluidKind::tears ? std::max(em.pore_count, 16u) : std::max(em.pore_count, 1u);
  em.pore_triangles.clear();
  em.pore_barycentrics.clear();
  for (std::uint32_t i = 0; i < count; ++i) {
    const double u = double(rng.uniform01()) * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    const std::size_t k = std::min(static_cast<std::size_t>(it - cumulative.begin()), tris.size() - 1);
    const float r1 = std::sqrt(rng.uniform01()), r2 = rng.uniform01();
    em.pore_triangles.push_back(tris[k]);
    em.pore_barycentrics.emplace_back(r1 * (1.0f - r2), r1 * r2);
  }
  return true;
}

float target_drive(const FluidEmitter& em, const Emotion* emotion) {
  if (em.manual_drive >= 0.0f) return std::min(em.manual_drive, 1.0f);
  if (emotion == nullptr) return 0.0f;
  float target = 0.0f;
  for (std::size_t k = 0; k < emotion_count; ++k) {
    const float thr = em.threshold[k];
    if (!(thr < 1.0f)) continue;
    const float v = (std::clamp(emotion->intensity[k], 0.0f, 1.0f) - thr) / (1.0f - thr);
    target = std::max(target, v);
  }
  return target;
}

}  // namespace

void emit_system(World& world) {
  const auto started = std::chrono::steady_clock::now();
  auto& settings = world.resource<FluidSettings>();
  auto& stats = world.resource<FluidStats>();
  auto& rng = world.resource<Pcg32>();
  const float dt = clock(world).dt();
  const auto* library = world.try_resource<FaceLibrary>();
  const double particle_volume_ul = double(settings.spacing) * settings.spacing * settings.spacing * 1e9;
  const float mass = particle_mass(settings);
  std::size_t alive = world.storage<Particle>().size();
  // Alive particles per face, kept up to date as this stage emits (by ascending face).
  std::vector<std::pair<Entity, std::uint32_t>> per_face;
  if (settings.max_particles_per_face > 0) {
    FluidScratch* scratch = world.try_resource<FluidScratch>();
    (void)count_particles_by_face(world.storage<Particle>().values(), per_face, workers(world),
                                  scratch != nullptr ? &scratch->counting : nullptr);
  }
  const auto face_count = [&per_face](Entity f) -> std::uint32_t& { return face_entry(per_face, f).second; };

  world.view<FluidEmitter>().each([&](Entity emitter_entity, FluidEmitter& em) {
    const Face* face = world.try_get<Face>(em.face);
    if (face == nullptr || library == nullptr || face->mesh >= library->meshes.size() || face->positions.empty()) {
      ++stats.emit_errors;
      return;
    }
    const FaceMesh& mesh = library->get(face->mesh);
    // Gameplay may write anything into FluidEmitter and Emotion: made sane before use (components/sanitize.hpp).
    sanitize(em, mesh.triangles.size());
    Emotion* emotion = world.try_get<Emotion>(em.face);
    if (emotion) sanitize(*emotion);
    // Lagged arousal: first-order response, rise and fall times of their own.
    const float target = target_drive(em, emotion);
    const float tau = target > em.drive ? em.rise_time : em.fall_time;
    em.drive += (target - em.drive) * (tau > 0.0f ? 1.0f - std::exp(-dt / tau) : 1.0f);
    em.drive = std::clamp(em.drive, 0.0f, 1.0f);
    if (!std::isfinite(em.drive)) em.drive = 0.0f;

    const double rate_ul = std::max(0.0, double(em.rate)) * std::pow(double(em.drive), double(std::max(em.rate_exponent, 0.1f)));
    em.owed += static_cast<float>(rate_ul * dt / particle_volume_ul);
    if (!std::isfinite(em.owed) || em.owed < 0.0f) em.owed = 0.0f;
    auto due = static_cast<std::uint32_t>(std::min(em.owed, 1.0e6f));
    if (due == 0) return;
    em.owed -= static_cast<float>(due);
    if (em.pore_triangles.empty() && !sample_sources(mesh, *face, em, rng)) {
      ++stats.emit_errors;
      return;
    }
    const std::vector<glm::vec3>& positions = face->positions;
    std::uint32_t& on_face = face_count(em.face);
    const std::uint32_t face_cap = settings.max_particles_per_face > 0 ? settings.max_particles_per_face
                                                                  : std::numeric_limits<std::uint32_t>::max();
    for (std::uint32_t k = 0; k < due; ++k) {
      if (alive >= settings.max_particles || on_face >= face_cap) {  // the caps hold: refuse and count, never exceed
        stats.refused_by_cap += due - k;
        break;
      }
      const std::uint32_t pore = rng.below(static_cast<std::uint32_t>(em.pore_triangles.size()));
      Particle p;
      p.triangle = em.pore_triangles[pore];
      // A little spread around the pore (±1/4 of the triangle) so that particles of one bead never
      // coincide (coincident particles exert no pressure on each other: no direction).
      // (Drawn one statement each: the order in which a call's arguments are evaluated is up to the
      // compiler, and the state must not be.)
      const float spread_c = rng.uniform(-0.25f, 0.25f);
      const float spread_b = rng.uniform(-0.25f, 0.25f);
      glm::vec2 bc = em.pore_barycentrics[pore] + glm::vec2(spread_b, spread_c);
      bc = glm::clamp(bc, glm::vec2(0.0f), glm::vec2(1.0f));
      if (bc.x + bc.y > 1.0f) bc /= (bc.x + bc.y);
      p.barycentric = bc;
      p.position = surface::point_on(mesh, positions, p.triangle, bc);
      p.velocity = em.initial_velocity;
      p.mass = mass;
      p.lifetime = em.lifetime;
      p.emitter = emitter_entity;
      p.face = em.face;
      p.density = settings.rest_density;
      if (em.mode == EmitMode::dropping) {
        p.state = ParticleState::free_fall;
        p.flags = particle_flag_dropping;
        p.position += surface::triangle_normal(mesh, positions, p.triangle) * settings.spacing;
      }
      const Entity e = world.commands().create();
      world.commands().add<Particle>(e, p);
      ++alive;
      ++on_face;
      ++em.emitted;
      ++stats.emitted;
    }
  });
  record_stage_ms(world, started, &FluidTimings::emit_ms, &FluidTimings::total_emit_ms);
}

}  // namespace xf
