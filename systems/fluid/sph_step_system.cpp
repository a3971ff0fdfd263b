// sph_step: SPH (xf::fluid, Müller 2003 + Akinci 2013 cohesion) on each face's particles, in fixed
// substeps. Particles are entities (one Particle component each). The stage first groups the
// component storage by face (sort_particles_by_face: each face's particles contiguous, so the
// threads' faces share no cache lines), then each face's substeps move its Particle components
// where they are: the solver reads positions and velocities through a stride, and copies them
// into its own sorted order anyway. The component stays the single hashed, snapshotted truth, and
// the per-thread working set holds only what it does not (normals, states through the substeps,
// the falling drops' start points). A face's drops have two or three neighbours each, so the
// solver finds each pair once and works out its terms once (fluid::SphMethod::pairs) instead of
// summing over every particle's own neighbour list.
//
// Integration per substep, by particle state:
//   free_fall  symplectic Euler under SPH + gravity;
//   on skin    only the tangential part a_t of the acceleration acts (the skin takes the normal
//              part). A drop is pinned (held, velocity zero) while |a_t| < pinning / s, s = ρ_i/ρ_self
//              its local size (small beads cling; bigger drops run); a running drop feels drag:
//              v ← (v + a_t Δt) / (1 + drag Δt) (implicit, unconditionally stable), and stops again
//              below stop_speed when the pull is too weak.
// The surface_constraint stage then puts on-skin particles back onto the moved surface.
//
// Falling drops never pass through the face: after the substeps, each free particle's path this
// tick (start → end, face space) is tested against the face as it is now (Face::positions) with
// the mesh's FaceCollider (face_collider.hpp). The path is the chord of the substeps (under
// gravity alone it bows by g·tick²/8 = 0.34 mm at most); every triangle blocks:
//   skin       the drop lands: on the hit triangle (attached to the skin again, sliding), its
//              velocity relative to the skin with the normal part removed; its position is the hit
//              point on the skin as it was at the start of the tick, like every on-skin particle at
//              this stage, so that the surface constraint carries it onto the skin as it is now.
//              Dropping-mode particles land the same way (and become ordinary surface drops): the
//              mode says how sweat leaves the pores (falling, not running), and a drop falling from
//              the forehead onto the brow lands there as a real one would.
//   non-skin   the eyeball, tear film, lashes, teeth and mouth take the drop in (it mixes with the
//              tear film, is caught by the lashes, or is in the mouth): flagged absorbed, removed and
//              counted by the surface constraint this tick; it is never left standing on the eye.
// The guard against tunnelling: a path that crosses nothing but ends (or, not having left through
// a back side, starts) behind its nearest triangle within half a particle spacing — a drop
// released 0.25 spacing off the skin that the moving skin overtook — lands there too; deeper than
// the release offset it also counts in FluidStats::ever_inside.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>

#include <components/face.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/workers.hpp>
#include <xf/fluid/fit.hpp>

#include "systems/fluid/fluid.hpp"
#include "systems/fluid/surface.hpp"

namespace xf {

std::size_t FluidFaceScratch::bytes() const {
  std::size_t b = 0;
  for (const std::vector<float>* v : {&nx, &ny, &nz}) b += v->capacity() * sizeof(float);
  return b + state.capacity() * sizeof(ParticleState) + falling_from.capacity() * sizeof(glm::vec3) +
         collider_boxes.bytes() +
         posed_weights.capacity() * sizeof(float) + solver.scratch_bytes();
}

const surface::PosedBoxes& FluidFaceScratch::posed_boxes(const surface::FaceCollider& collider,
                                                         const std::vector<float>& weights) {
  if (posed_collider != &collider || posed_weights != weights) {
    collider.pose(weights, collider_boxes);
    posed_collider = &collider;
    posed_weights = weights;
    lowest_down = glm::vec3(0.0f);
  }
  return collider_boxes;
}

float FluidFaceScratch::lowest_along(const surface::FaceCollider& collider, const FaceMesh& mesh,
                                     const std::vector<glm::vec3>& positions, const std::vector<float>& weights,
                                     glm::vec3 down) {
  const surface::PosedBoxes& boxes = posed_boxes(collider, weights);
  if (down != lowest_down || down == glm::vec3(0.0f)) {
    lowest = collider.lowest_along(mesh, positions, boxes, down);
    lowest_down = down;
  }
  return lowest;
}

const surface::FaceCollider* collider_for(FluidScratch& scratch, const std::shared_ptr<const FaceMesh>& mesh) {
  for (const auto& [m, c] : scratch.colliders)
    if (m == mesh) return c.get();
  scratch.colliders.emplace_back(mesh,
                                 std::make_shared<const surface::FaceCollider>(surface::FaceCollider::build(*mesh)));
  return scratch.colliders.back().second.get();
}

float particle_mass(const FluidSettings& s) {
  return fluid::mass_for_lattice(s.rest_density, s.spacing, s.support_radius);
}

float self_density(const fluid::SphParams& p) {
  return p.particle_mass * fluid::Kernels::make(p.support_radius).poly6_w(0.0f);
}

fluid::SphParams sph_params(const FluidSettings& s) {
  fluid::SphParams p;
  p.support_radius = s.support_radius;
  p.rest_density = s.rest_density;
  p.stiffness = s.stiffness;
  p.viscosity = s.viscosity;
  p.cohesion = s.cohesion;
  p.particle_mass = particle_mass(s);
  p.max_acceleration = s.max_sph_acceleration;
  return p;
}

glm::vec3 face_gravity(const Face& face, glm::vec3 g) {
  const glm::mat3 linear(face.face_to_world);
  const float det = glm::determinant(linear);
  if (!(std::abs(det) > 1e-12f)) return g;
  return glm::inverse(linear) * g;
}

namespace {

// A free drop whose path met the face (see the top of this file).
void resolve_contact(Particle& p, const surface::Contact& c, glm::vec3 velocity, float tick_dt, float release_offset,
                     const Face& face, const FaceMesh& mesh, FluidFaceGroup& group) {
  if (c.kind == surface::Contact::Kind::inside && c.depth > release_offset &&
      (p.flags & particle_flag_ever_inside) == 0) {
    p.flags |= particle_flag_ever_inside;
    ++group.ever_inside;
  }
  p.triangle = c.triangle;
  p.barycentric = c.barycentric;
  const glm::vec3 now = surface::point_on(mesh, face.positions, c.triangle, c.barycentric);
  if (!surface::walkable(mesh, c.triangle)) {
    p.position = now;
    p.velocity = glm::vec3(0.0f);
    p.flags |= particle_flag_absorbed;
    return;
  }
  const std::vector<glm::vec3>& before =
      face.previous_positions.size() == face.positions.size() ? face.previous_positions : face.positions;
  const glm::vec3 was = surface::point_on(mesh, before, c.triangle, c.barycentric);
  const glm::vec3 n = surface::triangle_normal(mesh, face.positions, c.triangle);
  glm::vec3 v = velocity - (tick_dt > 0.0f ? (now - was) / tick_dt : glm::vec3(0.0f));  // relative to the skin
  v -= glm::dot(v, n) * n;
  p.position = was;
  p.velocity = v;
  p.state = ParticleState::sliding;
  p.flags = static_cast<std::uint8_t>(p.flags & ~particle_flag_dropping);
  ++group.landed;
}

void step_face(float tick_dt, FluidFaceScratch& scratch, jobs::WorkerPool* pool, const FluidSettings& settings,
               FluidFaceGroup& group, FaceParticles members, std::vector<Particle>& particles) {
  const Face* face = group.face;
  const FaceMesh* mesh = group.mesh;
  const std::size_t n = members.size();
  if (n == 0) return;
  // The substeps move the Particle components where they are (the solver reads them in place);
  // the working set holds only what the components do not: the skin's normal under each on-skin
  // particle, the states through the substeps, and where each falling drop started this tick.
  for (std::vector<float>* v : {&scratch.nx, &scratch.ny, &scratch.nz}) fluid::fit(*v, n);
  fluid::fit(scratch.state, n);
  scratch.falling_from.clear();
  const std::vector<glm::vec3>* surface_positions = nullptr;
  if (face != nullptr && mesh != nullptr)
    surface_positions = face->previous_positions.size() == face->positions.size() ? &face->previous_positions : &face->positions;
  for (std::size_t k = 0; k < n; ++k) {
    const Particle& p = particles[members[k]];
    glm::vec3 nrm(0.0f);
    if (p.state != ParticleState::free_fall && surface_positions != nullptr && p.triangle < mesh->triangles.size())
      nrm = surface::triangle_normal(*mesh, *surface_positions, p.triangle);
    scratch.nx[k] = nrm.x;
    scratch.ny[k] = nrm.y;
    scratch.nz[k] = nrm.z;
    scratch.state[k] = p.state;
    if (p.state == ParticleState::free_fall) scratch.falling_from.push_back(p.position);
  }

  fluid::SphParams params = sph_params(settings);
  const glm::vec3 g = face != nullptr ? face_gravity(*face, settings.gravity) : settings.gravity;
  params.gravity = {g.x, g.y, g.z};
  scratch.solver.set_params(params);
  // Two or three neighbours per drop: each pair found and its terms worked out once (SphMethod).
  scratch.solver.set_method(fluid::SphMethod::pairs);
  const std::uint32_t substeps = std::max(settings.substeps, 1u);
  const float dt = tick_dt / static_cast<float>(substeps);
  // Per particle and substep, no division or square root: the size is ρ times 1/ρ_self, "pull <
  // pinning / size" is compared squared (both sides are not negative), and the drag's implicit
  // factor 1 / (1 + drag Δt) is worked out once.
  const float per_unit_density = 1.0f / self_density(params);
  const float pinning2 = settings.pinning > 0.0f ? settings.pinning * settings.pinning : -1.0f;  // -1: never pinned
  const float stop2 = settings.stop_speed > 0.0f ? settings.stop_speed * settings.stop_speed : -1.0f;
  const float damping = 1.0f / (1.0f + settings.drag * dt);

  Particle& first = particles[members.index != nullptr ? 0 : members.first];
  const fluid::SphParticles in{&first.position.x, &first.position.y, &first.position.z, &first.velocity.x,
                               &first.velocity.y, &first.velocity.z, n, sizeof(Particle), members.index};
  for (std::uint32_t s = 0; s < substeps; ++s) {
    scratch.solver.compute(in, fluid::SphForces{}, pool);  // results stay in the solver: result(k)
    for (std::size_t k = 0; k < n; ++k) {
      Particle& p = particles[members[k]];
      ParticleState& state = scratch.state[k];
      const fluid::SphResult r = scratch.solver.result(k);
      glm::vec3 acc(r.ax, r.ay, r.az);
      glm::vec3 vel = p.velocity;
      const glm::vec3 nrm(scratch.nx[k], scratch.ny[k], scratch.nz[k]);
      if (state == ParticleState::free_fall || nrm == glm::vec3(0.0f)) {
        vel += acc * dt;
      } else {
        const glm::vec3 a_t = acc - glm::dot(acc, nrm) * nrm;
        vel -= glm::dot(vel, nrm) * nrm;
        const float size = std::max(r.density * per_unit_density, 1.0f);
        const bool weak = glm::dot(a_t, a_t) * (size * size) < pinning2;  // |a_t| < pinning / size
        if (state == ParticleState::attached && weak) {
          vel = glm::vec3(0.0f);  // pinned: static friction holds the bead
        } else {
          vel = (vel + a_t * dt) * damping;
          state = ParticleState::sliding;
          if (weak && glm::dot(vel, vel) < stop2) {
            vel = glm::vec3(0.0f);
            state = ParticleState::attached;
          }
        }
      }
      p.velocity = vel;
      p.position += vel * dt;
    }
  }
  const bool collide = group.collider != nullptr && face->positions.size() == mesh->rest_positions.size();
  const float guard = 0.5f * settings.spacing, release_offset = 0.25f * settings.spacing;
  const float g_length = glm::length(g);
  const glm::vec3 down = g_length > 0.0f ? g / g_length : glm::vec3(0.0f);
  // A path lying wholly below the face's lowest point (along gravity) by more than two guards can
  // neither cross a triangle nor end within the guard of one (the nearest-triangle test reaches
  // one guard; the second is room for rounding): such drops, on their way to removal below the
  // head, skip the collider. Its answer there is "none", unless rounding in the crossing test
  // invents a hit on a path lying in a triangle's plane a millimetre below it. Found with the first
  // drop; never with no gravity, or a guard that is not positive.
  float clear_below = std::numeric_limits<float>::infinity();
  const surface::PosedBoxes* boxes = nullptr;  // posed when the first falling drop needs them
  std::size_t falling = 0;  // the next of falling_from (the substeps never change who is falling)
  for (std::size_t k = 0; k < n; ++k) {
    Particle& p = particles[members[k]];
    p.density = scratch.solver.result(k).density;
    p.state = scratch.state[k];
    if (p.state != ParticleState::free_fall) continue;
    const glm::vec3 from = scratch.falling_from[falling++];
    if (!collide) continue;
    // The collider's boxes for this face's pose, only when a drop is falling (once: the pose
    // check compares every morph weight).
    if (boxes == nullptr) {
      boxes = &scratch.posed_boxes(*group.collider, face->morph_weights);
      if (g_length > 0.0f && guard > 0.0f) {
        group.lowest = scratch.lowest_along(*group.collider, *mesh, face->positions, face->morph_weights, down);
        group.lowest_down = down;
        group.lowest_revision = face->revision;
        group.has_lowest = true;
        clear_below = group.lowest + 2.0f * guard;
      }
    }
    if (glm::dot(from, down) > clear_below && glm::dot(p.position, down) > clear_below) continue;
    const surface::Contact c = group.collider->collide(*mesh, face->positions, *boxes, from, p.position, guard);
    if (c.kind != surface::Contact::Kind::none) resolve_contact(p, c, p.velocity, tick_dt, release_offset, *face, *mesh, group);
  }
}

}  // namespace

void sph_step_system(World& world) {
  const auto started = std::chrono::steady_clock::now();
  auto& settings = world.resource<FluidSettings>();
  auto& scratch = world.resource<FluidScratch>();
  auto& storage = world.storage<Particle>();
  std::vector<Particle>& particles = storage.values();
  const auto* library = world.try_resource<FaceLibrary>();

  // Group the storage by face (faces never interact): each face's particles one run, by ascending
  // face entity, in an order that depends on the state only (see sort_particles_by_face).
  jobs::WorkerPool* pool = workers(world);
  sort_particles_by_face(storage, scratch, pool);
  const std::size_t groups = scratch.group_count;

  scratch.prepare_threads(pool);
  const float tick_dt = clock(world).dt();
  // The world is only read here, before any thread starts.
  scratch.faces.assign(groups, FluidFaceGroup{});
  for (std::size_t g = 0; g < groups; ++g) {
    const Face* face = world.try_get<Face>(scratch.groups[g].face);
    if (face == nullptr || library == nullptr || face->mesh >= library->meshes.size() || !library->meshes[face->mesh])
      continue;
    const std::shared_ptr<const FaceMesh>& mesh = library->meshes[face->mesh];
    FluidFaceGroup& group = scratch.faces[g];
    group.entity = scratch.groups[g].face;
    group.face = face;
    group.mesh = mesh.get();
    group.collider = collider_for(scratch, mesh);
  }
  auto solve = [&](std::size_t g, unsigned thread, jobs::WorkerPool* inner) {
    const auto began = std::chrono::steady_clock::now();
    step_face(tick_dt, scratch.per_thread[thread], inner, settings, scratch.faces[g], scratch.particles_of(g), particles);
    scratch.faces[g].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  };
  // Faces never interact, and a face's result does not depend on which thread solves it or in
  // which working set: with several faces, whole faces go to the threads (one hand-off per face
  // instead of one per pass per substep); a single face is split into blocks inside the solver.
  if (!jobs::runs_serially(pool, groups, 1)) {
    pool->for_items(groups, [&](std::size_t g, unsigned thread) { solve(g, thread, nullptr); });
  } else {
    // (Every face, as on the threads, before a face's exception is rethrown.)
    jobs::for_items(nullptr, groups, [&](std::size_t g, unsigned) { solve(g, 0, pool); });
  }
  // What the faces found, in group order (a fixed order whatever the threads did).
  auto& stats = world.resource<FluidStats>();
  for (const FluidFaceGroup& group : scratch.faces) {
    stats.landed += group.landed;
    stats.ever_inside += group.ever_inside;
  }
  if (auto* timings = world.try_resource<FluidTimings>()) {
    double faces_ms = 0.0;
    for (const FluidFaceGroup& group : scratch.faces) faces_ms += 1e3 * group.seconds;
    timings->sph_faces_ms = faces_ms;
    timings->total_sph_faces_ms += faces_ms;
  }
  record_stage_ms(world, started, &FluidTimings::sph_ms, &FluidTimings::total_sph_ms);
}

}  // namespace xf
