// surface_constraint: particles on the skin move with it, and stay on it until they drip.
//
// For each on-skin particle, every tick:
//   1. the skin carries it: its (triangle, barycentric) point is evaluated on the face as it is now
//      (Face::positions, written by the expression stage) instead of at the start of the tick
//      (Face::previous_positions);
//   2. it slides: the displacement the SPH stage gave it (tangential: gravity, pressure, viscosity,
//      cohesion, after pinning and drag) is added, and the point walks across triangle edges
//      towards the target through FaceTopology (welded, so UV seams are crossed), never onto a
//      non-skin triangle (the eyeball, teeth, lashes, the tear film): those edges are walls;
//   3. it is put exactly on the surface (closest point of the final triangle), so it can never be
//      inside the head;
//   4. it detaches where the skin turns away — gravity's pull off the surface, g·n, times the drop's
//      local size exceeds the adhesion (the underside of the chin and jaw, the nose tip), or where it
//      runs off the mesh boundary — and then falls freely, keeping the skin's velocity.
// Free particles are removed below the head, or when they fell onto the eye, lashes, teeth or mouth
// (the SPH stage's collision flags those absorbed); every particle at the end of its lifetime.
// Wetness is left where drops run and dries exponentially.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <components/face.hpp>
#include <xf/ecs/clock.hpp>

#include "systems/fluid/fluid.hpp"
#include "systems/fluid/surface.hpp"

namespace xf {

namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void count_left_region(FluidStats& stats, std::string_view region) {
  for (std::size_t i = 0; i < stats.left_region_names.size(); ++i)
    if (stats.left_region_names[i] == region) {
      ++stats.left_region_counts[i];
      return;
    }
  stats.left_region_names.emplace_back(region);
  stats.left_region_counts.push_back(1);
}

// Lowest point of the mesh along gravity, in face space (the height below which drops are gone).
float lowest_height(const Face& face, glm::vec3 down) {
  float lowest = -1e30f;
  for (const glm::vec3& p : face.positions) lowest = std::max(lowest, glm::dot(p, down));
  return lowest;
}

}  // namespace

void surface_constraint_system(World& world) {
  const auto started = std::chrono::steady_clock::now();
  auto& settings = world.resource<FluidSettings>();
  auto& stats = world.resource<FluidStats>();
  const float dt = clock(world).dt();
  const auto* library = world.try_resource<FaceLibrary>();
  const float particle_mass = fluid::mass_for_lattice(settings.rest_density, settings.spacing, settings.support_radius);
  const float self_density = particle_mass * fluid::Kernels::make(settings.support_radius).poly6_w(0.0f);

  // Per-face data, computed once per face per tick (particles of several faces interleave in
  // storage order; a face's lowest point is a pass over its vertices).
  struct FaceInfo {
    Entity entity;
    Face* face = nullptr;
    const FaceMesh* mesh = nullptr;
    Wetness* wet = nullptr;
    glm::vec3 g{0.0f}, down{0.0f, -1.0f, 0.0f};
    float floor_height = 0.0f;
  };
  std::vector<FaceInfo> infos;
  Entity cached_face = null_entity;
  Face* face = nullptr;
  const FaceMesh* mesh = nullptr;
  Wetness* wet = nullptr;
  glm::vec3 g(0.0f), down(0.0f, -1.0f, 0.0f);
  float floor_height = 0.0f;
  auto make_info = [&](Entity f) {
    FaceInfo info;
    info.entity = f;
    Face* fc = world.try_get<Face>(f);
    if (fc == nullptr || library == nullptr || fc->mesh >= library->meshes.size()) return info;
    const FaceMesh* m = &library->get(fc->mesh);
    if (fc->positions.size() != m->rest_positions.size()) return info;
    info.face = fc;
    info.mesh = m;
    const glm::mat3 linear(fc->face_to_world);
    info.g = std::abs(glm::determinant(linear)) > 1e-12f ? glm::inverse(linear) * settings.gravity : settings.gravity;
    const float gl = glm::length(info.g);
    info.down = gl > 0.0f ? info.g / gl : glm::vec3(0.0f, -1.0f, 0.0f);
    info.floor_height = lowest_height(*fc, info.down) + settings.remove_below;
    info.wet = world.try_get<Wetness>(f);
    if (info.wet != nullptr && info.wet->value.size() != fc->positions.size()) info.wet->value.assign(fc->positions.size(), 0.0f);
    return info;
  };
  auto select_face = [&](Entity f) {
    if (f == cached_face) return;
    cached_face = f;
    auto it = std::find_if(infos.begin(), infos.end(), [&](const FaceInfo& i) { return i.entity == f; });
    if (it == infos.end()) {
      infos.push_back(make_info(f));
      it = infos.end() - 1;
    }
    face = it->face;
    mesh = it->mesh;
    wet = it->wet;
    g = it->g;
    down = it->down;
    floor_height = it->floor_height;
  };

  auto& storage = world.storage<Particle>();
  const std::vector<Entity>& entities = storage.entities();
  std::vector<Particle>& particles = storage.values();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    Particle& p = particles[i];
    const Entity e = entities[i];
    auto remove = [&](std::uint64_t& counter) {
      world.commands().destroy(e);
      ++counter;
      ++stats.removed;
    };
    p.age += dt;
    if (!finite(p.position) || !finite(p.velocity) || !std::isfinite(p.density)) {
      remove(stats.removed_invalid);
      continue;
    }
    if (p.age >= p.lifetime) {
      remove(stats.removed_lifetime);
      continue;
    }
    select_face(p.face);
    if (face == nullptr) {
      remove(stats.removed_invalid);
      continue;
    }
    if (p.state == ParticleState::free_fall) {
      if ((p.flags & particle_flag_absorbed) != 0) remove(stats.removed_absorbed);  // see sph_step_system.cpp
      else if (glm::dot(p.position, down) > floor_height) remove(stats.removed_below);
      continue;
    }
    if (p.triangle >= mesh->triangles.size()) {
      remove(stats.removed_invalid);
      continue;
    }

    // 1. The skin carries the particle from where its point was at the start of the tick...
    const std::vector<glm::vec3>& before =
        face->previous_positions.size() == face->positions.size() ? face->previous_positions : face->positions;
    const glm::vec3 was = surface::point_on(*mesh, before, p.triangle, p.barycentric);
    const glm::vec3 carried = surface::point_on(*mesh, face->positions, p.triangle, p.barycentric);
    // 2. ... and it slides by what the SPH stage moved it, walking across edges.
    const glm::vec3 target = carried + (p.position - was);
    const surface::WalkResult hit = surface::walk(*mesh, face->positions, p.triangle, target);
    p.triangle = hit.triangle;
    p.barycentric = hit.barycentric;
    // 3. Exactly on the surface.
    p.position = surface::point_on(*mesh, face->positions, p.triangle, p.barycentric);
    const glm::vec3 n = surface::triangle_normal(*mesh, face->positions, p.triangle);
    p.velocity -= glm::dot(p.velocity, n) * n;
    if (hit.blocked && !hit.boundary) p.velocity = glm::vec3(0.0f);  // stopped at the eye's edge: no push into it
    // The independent check behind `ever_inside`: below the plane of its own triangle.
    const auto& tri = mesh->triangles[p.triangle];
    if (glm::dot(p.position - face->positions[tri[0]], n) < -1e-5f && (p.flags & particle_flag_ever_inside) == 0) {
      p.flags |= particle_flag_ever_inside;
      ++stats.ever_inside;
    }
    if (wet != nullptr && p.state == ParticleState::sliding) {
      const float w[3] = {1.0f - p.barycentric.x - p.barycentric.y, p.barycentric.x, p.barycentric.y};
      for (int c = 0; c < 3; ++c) {
        float& v = wet->value[tri[static_cast<std::size_t>(c)]];
        v = std::min(1.0f, v + wet->deposit * w[c]);
      }
    }

    // 4. Detach where the skin turns away (or the mesh ends).
    const float size = std::max(p.density / self_density, 1.0f);
    const bool falls_off = glm::dot(g, n) * size > settings.adhesion;
    // The mesh's open edges: at the eye openings the lashes and lid margin hold a drop (it must not
    // fall into the eye); elsewhere (neck, mouth, the cut at the back) it runs off the mesh.
    const bool runs_off = hit.boundary && !surface::near_eye(*mesh, p.triangle);
    if (hit.boundary && !runs_off) p.velocity = glm::vec3(0.0f);
    if (runs_off || falls_off) {
      count_left_region(stats, surface::region_of_triangle(*mesh, p.triangle));
      ++stats.detached;
      p.state = ParticleState::free_fall;
      p.velocity += dt > 0.0f ? (carried - was) / dt : glm::vec3(0.0f);
      p.position += n * (0.25f * settings.spacing);  // start just off the skin
    }
  }

  // Drying: each face's wetness relaxes towards 0 with its e-folding time; faces without a Wetness
  // get one (from the next tick on).
  world.view<Face>().each([&](Entity f, Face& fc) {
    Wetness* w = world.try_get<Wetness>(f);
    if (w == nullptr) {
      Wetness fresh;
      fresh.value.assign(fc.positions.size(), 0.0f);
      world.commands().add<Wetness>(f, std::move(fresh));
      return;
    }
    if (w->value.size() != fc.positions.size()) w->value.assign(fc.positions.size(), 0.0f);
    const float keep = w->drying_time > 0.0f ? std::exp(-dt / w->drying_time) : 0.0f;
    for (float& v : w->value) v *= keep;
  });

  if (auto* t = world.try_resource<FluidTimings>()) {
    t->surface_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    t->total_surface_ms += t->surface_ms;
    ++t->ticks;
  }
}

}  // namespace xf
