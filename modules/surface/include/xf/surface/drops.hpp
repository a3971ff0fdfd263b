#pragma once
// Drops on one moving face, without the ECS: the SPH substeps with the skin's contact model, falling
// drops against the posed face, and the surface constraint that carries drops with the skin, walks
// them across triangles and lets them drip. Templates over the caller's drop record (any struct with
// position, velocity, density, age, lifetime, triangle, barycentric, state and flags, such as
// xf::Particle), so the fluid systems move their components in place. The model and why it is so:
// docs/design.md, section Fluid.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

#include <xf/fluid/fit.hpp>
#include <xf/fluid/sph.hpp>
#include <xf/jobs/worker_pool.hpp>

#include "xf/surface/collider.hpp"
#include "xf/surface/drop_state.hpp"
#include "xf/surface/geometry.hpp"

namespace xf::surface {

// How far off the skin a detaching drop starts, and how deep behind the skin a falling drop may be
// before it counts as having been inside.
inline float release_offset(float spacing) { return 0.25f * spacing; }

// A lone particle's own SPH density: the unit of a drop's size (pinning and adhesion scale by it).
float self_density(const fluid::SphParams& p);

// The skin-contact parameters (FluidSettings has their meaning and units).
struct ContactParams {
  float spacing = 1.0e-3f, pinning = 12.0f, adhesion = 10.0f, drag = 150.0f, stop_speed = 2.0e-3f;
  float remove_below = 0.05f;
  std::uint32_t substeps = 3;
};

// One face as the drop functions see it. A null mesh: no usable face.
struct PosedFace {
  const FaceMesh* mesh = nullptr;
  const std::vector<glm::vec3>* positions = nullptr;  // now: the morph of *weights
  const std::vector<glm::vec3>* before = nullptr;     // at the start of the tick
  const std::vector<float>* weights = nullptr;
  const FaceCollider* collider = nullptr;
  glm::vec3 gravity{0.0f, -9.81f, 0.0f};  // in face space
};

// A face's drops in the caller's storage: base[first + k], or base[index[k]] with an index.
template <class P>
struct DropRange {
  P* base = nullptr;
  const std::uint32_t* index = nullptr;
  std::uint32_t first = 0, count = 0;
  [[nodiscard]] std::uint32_t position(std::size_t k) const {
    return index != nullptr ? index[k] : first + static_cast<std::uint32_t>(k);
  }
  [[nodiscard]] P& operator[](std::size_t k) const { return base[position(k)]; }
  [[nodiscard]] std::size_t size() const { return count; }
};

// The lowest point of a posed face along gravity's direction `down`.
struct LowestPoint {
  float height = 0.0f;
  glm::vec3 down{0.0f};
};

// One thread's working set: a face is solved entirely in one, so its size follows the largest face.
struct Workspace {
  fluid::SphSolver solver;
  std::vector<float> nx, ny, nz;        // per drop: the skin's normal under it (0: falling)
  std::vector<DropState> state;         // per drop, through the substeps
  std::vector<glm::vec3> falling_from;  // where each falling drop started the tick
  PosedBoxes collider_boxes;            // posed for posed_collider and posed_weights
  const FaceCollider* posed_collider = nullptr;
  std::vector<float> posed_weights;
  LowestPoint lowest;  // of that pose (down 0: none yet)

  [[nodiscard]] std::size_t bytes() const;
  // The collider's boxes for a face posed with `weights`, posed again only for another collider or
  // other weights (faces wearing one mesh in one pose share them).
  const PosedBoxes& posed_boxes(const FaceCollider& collider, const std::vector<float>& weights);
  float lowest_along(const PosedFace& face, glm::vec3 down);
};

struct StepResult {
  std::uint64_t landed = 0, ever_inside = 0;
  bool has_lowest = false;  // `lowest` was searched (a drop was falling)
  LowestPoint lowest;
};

enum class Removal : std::uint8_t { lifetime, below, invalid, absorbed };
struct ConstrainResult {
  std::vector<std::pair<std::uint32_t, Removal>> removals;  // storage position, why (in drop order)
  std::uint64_t detached = 0, ever_inside = 0;
  std::vector<std::string_view> left_region_names;  // where drops left the face, first-seen order
  std::vector<std::uint64_t> left_region_counts;
};

// Adds `by` drops that left the face at `region` to a (names, counts) list in first-seen order.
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

// One tick of drying: every value times `keep`, and 0 below `dry_below`.
void dry(std::vector<float>& wetness, float keep, float dry_below);

namespace detail {

inline bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

inline const std::vector<glm::vec3>& before_of(const PosedFace& f) {
  return f.before != nullptr && f.before->size() == f.positions->size() ? *f.before : *f.positions;
}

// A falling drop whose path met the face: absorbed by a non-skin triangle, else landed on the skin
// (at the hit point as it was at the start of the tick, its velocity relative to the skin and
// tangential), like every on-skin drop before the constraint.
template <class P>
void resolve_contact(P& p, const Contact& c, float tick_dt, float spacing, const PosedFace& face, StepResult& out) {
  const FaceMesh& mesh = *face.mesh;
  if (c.kind == Contact::Kind::inside && c.depth > release_offset(spacing) && (p.flags & drop_flag::ever_inside) == 0) {
    p.flags |= drop_flag::ever_inside;
    ++out.ever_inside;
  }
  p.triangle = c.triangle;
  p.barycentric = c.barycentric;
  const glm::vec3 now = point_on(mesh, *face.positions, c.triangle, c.barycentric);
  if (!walkable(mesh, c.triangle)) {
    p.position = now;
    p.velocity = glm::vec3(0.0f);
    p.flags |= drop_flag::absorbed;
    return;
  }
  const glm::vec3 was = point_on(mesh, before_of(face), c.triangle, c.barycentric);
  const glm::vec3 n = triangle_normal(mesh, *face.positions, c.triangle);
  glm::vec3 v = p.velocity - (tick_dt > 0.0f ? (now - was) / tick_dt : glm::vec3(0.0f));
  v -= glm::dot(v, n) * n;
  p.position = was;
  p.velocity = v;
  p.state = DropState::sliding;
  p.flags = static_cast<std::uint8_t>(p.flags & ~drop_flag::dropping);
  ++out.landed;
}

}  // namespace detail

// One tick of SPH for a face's drops (params.gravity in face space), in contact.substeps substeps:
// falling drops under SPH and gravity; drops on the skin feel only the tangential part, pinned while
// it is weaker than pinning / size, with implicit drag while running. Then each falling drop's path
// is tested against the face as it is now (FaceCollider), and lands or is absorbed.
template <class P>
void step_drops(const PosedFace& face, const fluid::SphParams& params, const ContactParams& contact, float tick_dt,
                Workspace& ws, jobs::WorkerPool* pool, DropRange<P> drops, StepResult& out) {
  const FaceMesh* mesh = face.mesh;
  const std::size_t n = drops.size();
  if (n == 0) return;
  for (std::vector<float>* v : {&ws.nx, &ws.ny, &ws.nz}) fluid::fit(*v, n);
  fluid::fit(ws.state, n);
  ws.falling_from.clear();
  const std::vector<glm::vec3>* surface_positions = mesh != nullptr ? &detail::before_of(face) : nullptr;
  for (std::size_t k = 0; k < n; ++k) {
    const P& p = drops[k];
    glm::vec3 nrm(0.0f);
    if (p.state != DropState::free_fall && surface_positions != nullptr && p.triangle < mesh->triangles.size())
      nrm = triangle_normal(*mesh, *surface_positions, p.triangle);
    ws.nx[k] = nrm.x;
    ws.ny[k] = nrm.y;
    ws.nz[k] = nrm.z;
    ws.state[k] = p.state;
    if (p.state == DropState::free_fall) ws.falling_from.push_back(p.position);
  }

  ws.solver.set_params(params);
  const std::uint32_t substeps = std::max(contact.substeps, 1u);
  const float dt = tick_dt / static_cast<float>(substeps);
  // No division or square root per drop: sizes times 1/ρ_self, pull and speed compared squared.
  const float per_unit_density = 1.0f / self_density(params);
  const float pinning2 = contact.pinning > 0.0f ? contact.pinning * contact.pinning : -1.0f;  // -1: never pinned
  const float stop2 = contact.stop_speed > 0.0f ? contact.stop_speed * contact.stop_speed : -1.0f;
  const float damping = 1.0f / (1.0f + contact.drag * dt);

  P& first = drops.base[drops.index != nullptr ? 0 : drops.first];
  const fluid::SphParticles in{&first.position.x,
                               &first.position.y,
                               &first.position.z,
                               &first.velocity.x,
                               &first.velocity.y,
                               &first.velocity.z,
                               n,
                               sizeof(P),
                               drops.index};
  for (std::uint32_t s = 0; s < substeps; ++s) {
    ws.solver.compute(in, fluid::SphForces{}, pool);
    for (std::size_t k = 0; k < n; ++k) {
      P& p = drops[k];
      DropState& state = ws.state[k];
      const fluid::SphResult r = ws.solver.result(k);
      glm::vec3 acc(r.ax, r.ay, r.az);
      glm::vec3 vel = p.velocity;
      const glm::vec3 nrm(ws.nx[k], ws.ny[k], ws.nz[k]);
      if (state == DropState::free_fall || nrm == glm::vec3(0.0f)) {
        vel += acc * dt;
      } else {
        const glm::vec3 a_t = acc - glm::dot(acc, nrm) * nrm;
        vel -= glm::dot(vel, nrm) * nrm;
        const float size = std::max(r.density * per_unit_density, 1.0f);
        const bool weak = glm::dot(a_t, a_t) * (size * size) < pinning2;  // |a_t| < pinning / size
        if (state == DropState::attached && weak) {
          vel = glm::vec3(0.0f);  // pinned
        } else {
          vel = (vel + a_t * dt) * damping;
          state = DropState::sliding;
          if (weak && glm::dot(vel, vel) < stop2) {
            vel = glm::vec3(0.0f);
            state = DropState::attached;
          }
        }
      }
      p.velocity = vel;
      p.position += vel * dt;
    }
  }
  const bool collide = face.collider != nullptr && face.positions->size() == mesh->rest_positions.size();
  const float guard = 0.5f * contact.spacing;
  const glm::vec3 g(params.gravity[0], params.gravity[1], params.gravity[2]);
  const float g_length = glm::length(g);
  const glm::vec3 down = g_length > 0.0f ? g / g_length : glm::vec3(0.0f);
  // A path wholly more than two guards below the face's lowest point can meet nothing: skipped.
  float clear_below = std::numeric_limits<float>::infinity();
  const PosedBoxes* boxes = nullptr;  // posed for the first falling drop
  std::size_t falling = 0;            // the next of falling_from
  for (std::size_t k = 0; k < n; ++k) {
    P& p = drops[k];
    p.density = ws.solver.result(k).density;
    p.state = ws.state[k];
    if (p.state != DropState::free_fall) continue;
    const glm::vec3 from = ws.falling_from[falling++];
    if (!collide) continue;
    if (boxes == nullptr) {
      boxes = &ws.posed_boxes(*face.collider, *face.weights);
      if (g_length > 0.0f && guard > 0.0f) {
        out.lowest = {ws.lowest_along(face, down), down};
        out.has_lowest = true;
        clear_below = out.lowest.height + 2.0f * guard;
      }
    }
    if (glm::dot(from, down) > clear_below && glm::dot(p.position, down) > clear_below) continue;
    const Contact c = face.collider->collide(*mesh, *face.positions, *boxes, from, p.position, guard);
    if (c.kind != Contact::Kind::none) detail::resolve_contact(p, c, tick_dt, contact.spacing, face, out);
  }
}

// The skin after the SPH step, for one face's drops: each drop ages; on-skin drops are carried by
// the skin (their point on the face as it is now), slide by what the SPH step moved them, walking
// across triangle edges (never onto non-skin), are put exactly on the surface, wet it (`wetness`,
// per vertex, `deposit` per sliding drop and tick) and detach where gravity's pull off the skin
// beats adhesion or they run off the mesh (not at the eye openings). Falling drops are removed
// below the face (`known`: its lowest point if already found) or when absorbed; any drop at the
// end of its lifetime, or with a non-finite state or no usable face.
template <class P>
void constrain_drops(const PosedFace& face, const ContactParams& contact, float per_self_density, float dt,
                     const LowestPoint* known, std::vector<float>* wetness, float deposit, Workspace& ws,
                     DropRange<P> drops, ConstrainResult& out) {
  out.removals.clear();
  out.detached = out.ever_inside = 0;
  out.left_region_names.clear();
  out.left_region_counts.clear();
  const FaceMesh* mesh = face.mesh;
  const glm::vec3 g = face.gravity;
  glm::vec3 down(0.0f, -1.0f, 0.0f);
  if (const float gl = glm::length(g); gl > 0.0f) down = g / gl;
  float floor_height = 0.0f;
  bool have_floor = false;  // searched only when a drop is falling
  const std::vector<glm::vec3>* before = mesh != nullptr ? &detail::before_of(face) : nullptr;

  for (std::size_t m = 0; m < drops.size(); ++m) {
    const std::uint32_t i = drops.position(m);
    P& p = drops.base[i];
    auto remove = [&](Removal why) { out.removals.emplace_back(i, why); };
    p.age += dt;
    if (!detail::finite(p.position) || !detail::finite(p.velocity) || !std::isfinite(p.density)) {
      remove(Removal::invalid);
      continue;
    }
    if (p.age >= p.lifetime) {
      remove(Removal::lifetime);
      continue;
    }
    if (mesh == nullptr) {
      remove(Removal::invalid);
      continue;
    }
    if (p.state == DropState::free_fall) {
      if ((p.flags & drop_flag::absorbed) != 0) {
        remove(Removal::absorbed);
        continue;
      }
      if (!have_floor) {
        floor_height = (known != nullptr && known->down == down ? known->height : ws.lowest_along(face, down)) +
                       contact.remove_below;
        have_floor = true;
      }
      if (glm::dot(p.position, down) > floor_height) remove(Removal::below);
      continue;
    }
    if (p.triangle >= mesh->triangles.size()) {
      remove(Removal::invalid);
      continue;
    }
    const std::vector<glm::vec3>& now = *face.positions;
    // Carried from where its point was at the start of the tick; a pinned drop (not moved by the
    // SPH step) keeps its triangle and barycentric, and a moved one walks.
    const glm::vec3 was = point_on(*mesh, *before, p.triangle, p.barycentric);
    const glm::vec3 carried = point_on(*mesh, now, p.triangle, p.barycentric);
    WalkResult hit;
    if (p.position == was) {
      hit.triangle = p.triangle;
      hit.barycentric = p.barycentric;
      p.position = carried;
    } else {
      hit = walk(*mesh, now, p.triangle, carried + (p.position - was));
      p.triangle = hit.triangle;
      p.barycentric = hit.barycentric;
      p.position = point_on(*mesh, now, p.triangle, p.barycentric);
    }
    const glm::vec3 n = triangle_normal(*mesh, now, p.triangle);
    p.velocity -= glm::dot(p.velocity, n) * n;
    if (hit.blocked && !hit.boundary) p.velocity = glm::vec3(0.0f);  // stopped at the eye's edge
    // The independent check behind ever_inside: below the plane of its own triangle.
    const auto& tri = mesh->triangles[p.triangle];
    if (glm::dot(p.position - now[tri[0]], n) < -1e-5f && (p.flags & drop_flag::ever_inside) == 0) {
      p.flags |= drop_flag::ever_inside;
      ++out.ever_inside;
    }
    if (wetness != nullptr && p.state == DropState::sliding) {
      const float w[3] = {1.0f - p.barycentric.x - p.barycentric.y, p.barycentric.x, p.barycentric.y};
      for (int c = 0; c < 3; ++c) {
        float& v = (*wetness)[tri[static_cast<std::size_t>(c)]];
        v = std::min(1.0f, v + deposit * w[c]);
      }
    }
    const float size = std::max(p.density * per_self_density, 1.0f);
    const bool falls_off = glm::dot(g, n) * size > contact.adhesion;
    // At the eye openings the lashes and lid margin hold a drop; elsewhere it runs off the mesh.
    const bool runs_off = hit.boundary && !near_eye(*mesh, p.triangle);
    if (hit.boundary && !runs_off) p.velocity = glm::vec3(0.0f);
    if (runs_off || falls_off) {
      count_left_region(out.left_region_names, out.left_region_counts, region_of_triangle(*mesh, p.triangle), 1);
      ++out.detached;
      p.state = DropState::free_fall;
      p.velocity += dt > 0.0f ? (carried - was) / dt : glm::vec3(0.0f);
      p.position += n * release_offset(contact.spacing);
    }
  }
}

}  // namespace xf::surface
