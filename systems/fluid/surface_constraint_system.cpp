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
//
// Faces are independent (a particle reads and writes only itself, its own face's mesh and its own
// face's Wetness), so with several faces they go to the worker threads, one face per task; what a
// face decides (removals, counters, where drops left) is kept per face and applied in face order
// afterwards, so the results are bit-identical for any thread count.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>

#include <components/face.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/workers.hpp>

#include "systems/fluid/fluid.hpp"
#include "systems/fluid/surface.hpp"

namespace xf {

namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Adds `by` drops that left the face at `region` (names in first-seen order: a face's own list of
// views, or FluidStats' strings when the faces' lists are merged).
template <class Names>
void count_left_region(Names& names, std::vector<std::uint64_t>& counts, std::string_view region, std::uint64_t by) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == region) {
      counts[i] += by;
      return;
    }
  names.emplace_back(region);
  counts.push_back(by);
}

// One face as this stage sees it, resolved from the world before any thread starts.
struct SurfaceFace {
  Face* face = nullptr;  // null: no usable face (its particles are removed as invalid)
  const FaceMesh* mesh = nullptr;
  const surface::FaceCollider* collider = nullptr;  // its mesh's: finds the face's lowest point
  Wetness* wet = nullptr;
  const FluidFaceGroup* sph = nullptr;  // what the SPH stage found for this face this tick, if it ran
};

struct Constants {
  const FluidSettings& settings;
  float dt;
  float per_self_density;  // 1 / a particle's own SPH density (that density is the unit of a drop's size)
};

void constrain_face(const Constants& k, const SurfaceFace& sf, FaceParticles members, std::vector<Particle>& particles,
                    const std::vector<Entity>& entities, FluidFaceScratch& scratch, FluidSurfaceGroup& out) {
  out.removals.clear();
  out.detached = out.ever_inside = 0;
  out.left_region_names.clear();
  out.left_region_counts.clear();
  const FluidSettings& settings = k.settings;
  Face* face = sf.face;
  const FaceMesh* mesh = sf.mesh;
  const glm::vec3 g = face != nullptr ? face_gravity(*face, settings.gravity) : settings.gravity;
  glm::vec3 down(0.0f, -1.0f, 0.0f);
  if (const float gl = glm::length(g); gl > 0.0f) down = g / gl;
  float floor_height = 0.0f;
  bool have_floor = false;  // found only when a drop is falling (a search of the collider's boxes)
  const std::vector<glm::vec3>* before = nullptr;
  if (face != nullptr)
    before = face->previous_positions.size() == face->positions.size() ? &face->previous_positions : &face->positions;

  for (std::size_t m = 0; m < members.size(); ++m) {
    const std::uint32_t i = members[m];
    Particle& p = particles[i];
    auto remove = [&](Removal why) { out.removals.emplace_back(entities[i], why); };
    p.age += k.dt;
    if (!finite(p.position) || !finite(p.velocity) || !std::isfinite(p.density)) {
      remove(Removal::invalid);
      continue;
    }
    if (p.age >= p.lifetime) {
      remove(Removal::lifetime);
      continue;
    }
    if (face == nullptr) {
      remove(Removal::invalid);
      continue;
    }
    if (p.state == ParticleState::free_fall) {
      if ((p.flags & particle_flag_absorbed) != 0) {  // see sph_step_system.cpp
        remove(Removal::absorbed);
        continue;
      }
      if (!have_floor) {
        // The lowest point of the face's surface along gravity, found through the collider's
        // boxes. Like the drops' collision, this relies on Face::positions being the morph of
        // Face::morph_weights (face_collider.hpp). Usually found already: the SPH stage searched
        // it this tick when the face had a drop falling, and left it in its view of the face (the
        // same float: the same positions, boxes and direction), unless the face moved since;
        // otherwise the boxes are posed (or this thread's last pose reused) and searched here.
        const FluidFaceGroup* sph = sf.sph;
        const bool known = sph != nullptr && sph->has_lowest && sph->lowest_revision == face->revision &&
                           sph->lowest_down == down;
        floor_height = (known ? sph->lowest
                              : scratch.lowest_along(*sf.collider, *mesh, face->positions, face->morph_weights, down)) +
                       settings.remove_below;
        have_floor = true;
      }
      if (glm::dot(p.position, down) > floor_height) remove(Removal::below);
      continue;
    }
    if (p.triangle >= mesh->triangles.size()) {
      remove(Removal::invalid);
      continue;
    }

    // 1. The skin carries the particle from where its point was at the start of the tick...
    const glm::vec3 was = surface::point_on(*mesh, *before, p.triangle, p.barycentric);
    const glm::vec3 carried = surface::point_on(*mesh, face->positions, p.triangle, p.barycentric);
    // 2. ... and it slides by what the SPH stage moved it, walking across edges. A pinned drop
    // (the SPH stage left it where it was) keeps its triangle and barycentric: the skin alone
    // carries it, with no walk (which would only find the same point again, up to rounding).
    surface::WalkResult hit;
    if (p.position == was) {
      hit.triangle = p.triangle;
      hit.barycentric = p.barycentric;
      p.position = carried;
    } else {
      hit = surface::walk(*mesh, face->positions, p.triangle, carried + (p.position - was));
      p.triangle = hit.triangle;
      p.barycentric = hit.barycentric;
      // 3. Exactly on the surface.
      p.position = surface::point_on(*mesh, face->positions, p.triangle, p.barycentric);
    }
    const glm::vec3 n = surface::triangle_normal(*mesh, face->positions, p.triangle);
    p.velocity -= glm::dot(p.velocity, n) * n;
    if (hit.blocked && !hit.boundary) p.velocity = glm::vec3(0.0f);  // stopped at the eye's edge: no push into it
    // The independent check behind `ever_inside`: below the plane of its own triangle.
    const auto& tri = mesh->triangles[p.triangle];
    if (glm::dot(p.position - face->positions[tri[0]], n) < -1e-5f && (p.flags & particle_flag_ever_inside) == 0) {
      p.flags |= particle_flag_ever_inside;
      ++out.ever_inside;
    }
    if (sf.wet != nullptr && p.state == ParticleState::sliding) {
      const float w[3] = {1.0f - p.barycentric.x - p.barycentric.y, p.barycentric.x, p.barycentric.y};
      for (int c = 0; c < 3; ++c) {
        float& v = sf.wet->value[tri[static_cast<std::size_t>(c)]];
        v = std::min(1.0f, v + sf.wet->deposit * w[c]);
      }
    }

    // 4. Detach where the skin turns away (or the mesh ends).
    const float size = std::max(p.density * k.per_self_density, 1.0f);
    const bool falls_off = glm::dot(g, n) * size > settings.adhesion;
    // The mesh's open edges: at the eye openings the lashes and lid margin hold a drop (it must not
    // fall into the eye); elsewhere (neck, mouth, the cut at the back) it runs off the mesh.
    const bool runs_off = hit.boundary && !surface::near_eye(*mesh, p.triangle);
    if (hit.boundary && !runs_off) p.velocity = glm::vec3(0.0f);
    if (runs_off || falls_off) {
      count_left_region(out.left_region_names, out.left_region_counts, surface::region_of_triangle(*mesh, p.triangle), 1);
      ++out.detached;
      p.state = ParticleState::free_fall;
      p.velocity += k.dt > 0.0f ? (carried - was) / k.dt : glm::vec3(0.0f);
      p.position += n * (0.25f * settings.spacing);  // start just off the skin
    }
  }
}

// One tick of drying: every vertex's wetness times `keep`, and 0 below Wetness::dry_below. Every
// vertex of every face, every tick: one copy per CPU generation (picked when the program loads),
// the same bits in each (a multiply and a compare per value).
__attribute__((target_clones("avx512f", "avx2", "default"))) void dry(std::vector<float>& wetness, float keep) {
  for (float& v : wetness) {
    v *= keep;
    v = v < Wetness::dry_below ? 0.0f : v;
  }
}

}  // namespace

void surface_constraint_system(World& world) {
  const auto started = std::chrono::steady_clock::now();
  auto& settings = world.resource<FluidSettings>();
  auto& stats = world.resource<FluidStats>();
  auto& scratch = world.resource<FluidScratch>();
  const float dt = clock(world).dt();
  const auto* library = world.try_resource<FaceLibrary>();
  const Constants constants{settings, dt, 1.0f / self_density(sph_params(settings))};

  auto& storage = world.storage<Particle>();
  std::vector<Particle>& particles = storage.values();
  jobs::WorkerPool* pool = workers(world);
  group_particles_by_face(particles, scratch, pool);
  const std::size_t groups = scratch.group_count;

  // The world is only read here, before any thread starts.
  std::vector<SurfaceFace> faces(groups);
  for (std::size_t g = 0; g < groups; ++g) {
    const Entity f = scratch.groups[g].face;
    Face* fc = world.try_get<Face>(f);
    if (fc == nullptr || library == nullptr || fc->mesh >= library->meshes.size()) continue;
    const std::shared_ptr<const FaceMesh>& mesh = library->meshes[fc->mesh];
    if (!mesh || fc->positions.size() != mesh->rest_positions.size()) continue;
    Wetness* wet = world.try_get<Wetness>(f);
    if (wet != nullptr && wet->value.size() != fc->positions.size()) wet->value.assign(fc->positions.size(), 0.0f);
    faces[g] = {fc, mesh.get(), collider_for(scratch, mesh), wet, nullptr};
    // The SPH stage's view of the same face (both list faces by ascending entity).
    for (const FluidFaceGroup& group : scratch.faces)
      if (group.entity == f && group.face == fc) faces[g].sph = &group;
  }
  if (scratch.surface.size() < groups) scratch.surface.resize(groups);
  scratch.prepare_threads(pool);
  // The SPH stage's working sets are free now; a face uses its thread's one for the posed boxes.
  jobs::for_items(pool, groups, [&](std::size_t g, unsigned thread) {
    constrain_face(constants, faces[g], scratch.particles_of(g), particles, storage.entities(),
                   scratch.per_thread[thread], scratch.surface[g]);
  });

  // What the faces decided, in face order.
  for (std::size_t g = 0; g < groups; ++g) {
    const FluidSurfaceGroup& r = scratch.surface[g];
    for (const auto& [e, why] : r.removals) {
      world.commands().destroy(e);
      ++stats.removed;
      switch (why) {
        case Removal::lifetime: ++stats.removed_lifetime; break;
        case Removal::below: ++stats.removed_below; break;
        case Removal::invalid: ++stats.removed_invalid; break;
        case Removal::absorbed: ++stats.removed_absorbed; break;
      }
    }
    stats.detached += r.detached;
    stats.ever_inside += r.ever_inside;
    for (std::size_t i = 0; i < r.left_region_names.size(); ++i)
      count_left_region(stats.left_region_names, stats.left_region_counts, r.left_region_names[i], r.left_region_counts[i]);
  }

  // Drying: each face's wetness relaxes towards 0 with its e-folding time, and is 0 below
  // Wetness::dry_below (a pass over its vertices: per face on the threads too); faces without a
  // Wetness get one (from the next tick on).
  std::vector<Wetness*> drying;
  world.view<Face>().each([&](Entity f, Face& fc) {
    Wetness* w = world.try_get<Wetness>(f);
    if (w == nullptr) {
      Wetness fresh;
      fresh.value.assign(fc.positions.size(), 0.0f);
      world.commands().add<Wetness>(f, std::move(fresh));
      return;
    }
    if (w->value.size() != fc.positions.size()) w->value.assign(fc.positions.size(), 0.0f);
    drying.push_back(w);
  });
  jobs::for_items(pool, drying.size(), [&](std::size_t i, unsigned) {
    Wetness& w = *drying[i];
    dry(w.value, w.drying_time > 0.0f ? std::exp(-dt / w.drying_time) : 0.0f);
  });

  // The SPH stage's lowest points were for this tick: used once (a second surface stage without an
  // SPH stage between them searches again).
  for (FluidFaceGroup& group : scratch.faces) group.has_lowest = false;
  record_stage_ms(world, started, &FluidTimings::surface_ms, &FluidTimings::total_surface_ms);
  if (auto* t = world.try_resource<FluidTimings>()) ++t->ticks;
}

}  // namespace xf
