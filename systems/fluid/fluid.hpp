#pragma once
// Sweat and tears: the fluid stages of the fixed tick and the resources they share.
//
//   emit                emit_system                 emitters spawn particles (world RNG, command buffer)
//   sph_step            sph_step_system             SPH (xf::fluid) on each face's particles, substepped;
//                                                   on the skin: tangential motion with pinning and drag;
//                                                   falling drops collide with the face (land or are absorbed)
//   surface_constraint  surface_constraint_system   the skin carries attached drops, they walk across
//                                                   triangles, detach, drip, dry; wetness; removal
//
//   xf::install_fluid(world, schedule);             // after install_core(); needs a FaceLibrary
//   auto e = world.create();
//   world.add<xf::FluidEmitter>(e, xf::make_sweat_emitter(face_entity));
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include <components/fluid_emitter.hpp>
#include <components/particle.hpp>
#include <components/wetness.hpp>
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>
#include <xf/fluid/sph.hpp>

#include <systems/fluid/face_collider.hpp>

namespace xf {

// Fluid parameters (a state resource, "fluid_settings"). Face scale: a particle is a 1 mm cube of
// water, 1 µL, 1 mg; h = 2 mm.
//
// Stability: each tick runs `substeps` explicit SPH substeps of Δt = tick / substeps. The defaults
// (1/60 s, 3 substeps: Δt = 5.6 ms) meet the CFL condition Δt ≤ 0.4 h / (c + v) with
// c = sqrt(stiffness) = 0.071 m/s for speeds v up to 0.073 m/s ((0.4 · 2 mm) / 0.144 m/s = 5.6 ms;
// drops on skin run at most pull / drag = 9.81 / 150 = 6.5 cm/s), and the explicit-viscosity limit
// 0.125 h² ρ0 / μ = 25 ms. The SPH acceleration is capped at 50 m/s² as a safety clamp (a particle
// jammed into a bead by the moving skin); at that cap Monaghan's force criterion
// 0.25 sqrt(h / a) = 1.6 ms is not met, so the cap, not the step, is what bounds such a particle.
// Free-falling drops are mostly alone (no SPH force) and fall under gravity exactly. The low speed
// of sound is what keeps 3 substeps enough, and why the fluid is only weakly incompressible.
struct FluidSettings {
  float spacing = 1.0e-3f;          // m, rest particle spacing (particle volume = spacing³)
  float support_radius = 2.0e-3f;   // m, h
  float rest_density = 1000.0f;     // kg/m³
  float stiffness = 0.005f;         // m²/s² (c = 0.071 m/s)
  float viscosity = 0.02f;          // Müller μ
  float cohesion = 0.02f;           // Akinci γ
  float max_sph_acceleration = 50.0f;  // m/s²
  std::uint32_t substeps = 3;
  glm::vec3 gravity{0.0f, -9.81f, 0.0f};  // world space, m/s²
  // Skin contact (water on skin beads: contact angle ~90°). Thresholds are for one isolated
  // particle and fall with the local drop size s = ρ_i / ρ_self (ρ_self: a particle's own density).
  float pinning = 12.0f;            // m/s²: tangential pull needed to start a drop of size 1 running
  float adhesion = 10.0f;           // m/s²: pull away from the skin a drop of size 1 withstands
  float drag = 150.0f;              // 1/s: running-drop friction (terminal speed = pull / drag)
  float stop_speed = 2.0e-3f;       // m/s: a running drop slower than this, with too little pull, stops
  float remove_below = 0.05f;       // m below the mesh's lowest point a falling drop is removed
  std::uint32_t max_particles = 6000;  // hard cap over the world; emission beyond it is refused and counted
  // Cap per face (0: none), so that one character's flood of tears cannot take the whole world's
  // budget and leave the next character dry; refusals count in refused_by_cap too.
  std::uint32_t max_particles_per_face = 2000;
};

constexpr auto xf_fields(const FluidSettings*) {
  return std::tuple{&FluidSettings::spacing,      &FluidSettings::support_radius, &FluidSettings::rest_density,
                    &FluidSettings::stiffness,    &FluidSettings::viscosity,      &FluidSettings::cohesion,
                    &FluidSettings::max_sph_acceleration, &FluidSettings::substeps, &FluidSettings::gravity,
                    &FluidSettings::pinning,      &FluidSettings::adhesion,       &FluidSettings::drag,
                    &FluidSettings::stop_speed,   &FluidSettings::remove_below,   &FluidSettings::max_particles,
                    &FluidSettings::max_particles_per_face};
}

// The SPH parameters for a face-space solve (gravity set by the caller).
fluid::SphParams sph_params(const FluidSettings& s);
// Mass of one particle: the lattice mass for which a bead at rest spacing has the rest density.
float particle_mass(const FluidSettings& s);
// A lone particle's own SPH density, the unit of a drop's size (pinning and adhesion scale by it).
float self_density(const fluid::SphParams& p);

// Counters (a state resource, "fluid_stats"): they are part of what a run produced.
struct FluidStats {
  std::uint64_t emitted = 0;
  std::uint64_t removed = 0;             // = lifetime + below + invalid + absorbed
  std::uint64_t removed_lifetime = 0;
  std::uint64_t removed_below = 0;       // fell below the head
  std::uint64_t removed_invalid = 0;     // non-finite state or a face that vanished
  std::uint64_t removed_absorbed = 0;    // a falling drop hit the eyeball, tear film, lashes, teeth or mouth
  std::uint64_t refused_by_cap = 0;      // emissions refused: max_particles or max_particles_per_face reached
  std::uint64_t detached = 0;            // left the skin (dripped, fell off an edge)
  std::uint64_t landed = 0;              // falling drops that hit the skin and re-attached
  std::uint64_t ever_inside = 0;         // particles found below the skin (should stay 0): on the skin,
                                         // or falling and caught behind it deeper than the release offset
  std::uint64_t emit_errors = 0;         // emitter ticks skipped: no face, no mesh, no such region
  std::vector<std::string> left_region_names;   // where drops left the face, first-seen order
  std::vector<std::uint64_t> left_region_counts;
};

constexpr auto xf_fields(const FluidStats*) {
  return std::tuple{&FluidStats::emitted,         &FluidStats::removed,       &FluidStats::removed_lifetime,
                    &FluidStats::removed_below,   &FluidStats::removed_invalid, &FluidStats::removed_absorbed,
                    &FluidStats::refused_by_cap,  &FluidStats::detached,      &FluidStats::landed,
                    &FluidStats::ever_inside,     &FluidStats::emit_errors,
                    &FluidStats::left_region_names, &FluidStats::left_region_counts};
}

// Wall-clock cost of the last tick per stage (transient: not simulation state).
struct FluidTimings {
  double emit_ms = 0.0, sph_ms = 0.0, surface_ms = 0.0;
  double total_emit_ms = 0.0, total_sph_ms = 0.0, total_surface_ms = 0.0;
  // The SPH stage's faces, each one's solve on its thread, summed (threads × sph_ms minus this
  // is the time the threads waited: for one another, or on the stage's serial part).
  double sph_faces_ms = 0.0, total_sph_faces_ms = 0.0;
  std::uint64_t ticks = 0;
};
// Stores the time since `started` as a stage's last and running total cost, where the world has
// the FluidTimings resource.
void record_stage_ms(World& world, std::chrono::steady_clock::time_point started, double FluidTimings::*last,
                     double FluidTimings::*total);

struct Face;
struct FaceMesh;

// One thread's SPH working set: a face is solved entirely by one thread in one of these, so its
// size follows the largest face, not the whole world.
struct FluidFaceScratch {
  fluid::SphSolver solver;  // its results (accelerations, densities) are read where it keeps them
  // The substeps move the face's Particle components in place; per particle of the face:
  std::vector<float> nx, ny, nz;  // triangle normal of on-skin particles
  std::vector<ParticleState> state;  // the particles' states through the substeps
  std::vector<glm::vec3> falling_from;  // where each free-falling one started the tick, in face order
  surface::PosedBoxes collider_boxes;  // the collider's node boxes for the face being solved,
  const surface::FaceCollider* posed_collider = nullptr;  // posed for this collider and these weights
  std::vector<float> posed_weights;
  glm::vec3 lowest_down{0.0f};  // the last lowest_along() of this pose: along this (0: none yet)
  float lowest = 0.0f;

  // Bytes of working memory held (the arrays' capacities, the posed boxes, the solver's own).
  [[nodiscard]] std::size_t bytes() const;
  // The collider's node boxes for a face posed with `weights` (both stages use them: falling drops'
  // paths, the lowest point of the face), posed again only when this working set's last pose was
  // of another collider or other weights (faces wearing the same mesh in the same pose share it).
  const surface::PosedBoxes& posed_boxes(const surface::FaceCollider& collider, const std::vector<float>& weights);
  // The collider's lowest_along(down) for that pose (the SPH stage's skip of drops below the face,
  // and the surface stage's removal floor where the SPH stage did not search it: see
  // FluidFaceGroup::lowest): searched again only for another pose or another direction.
  float lowest_along(const surface::FaceCollider& collider, const FaceMesh& mesh,
                     const std::vector<glm::vec3>& positions, const std::vector<float>& weights, glm::vec3 down);
};

// One face's share of the SPH stage (a group of particles solved by one thread): what it found,
// merged into FluidStats in group order after the threads join.
struct FluidFaceGroup {
  Entity entity{};
  const Face* face = nullptr;  // null: no usable face
  const FaceMesh* mesh = nullptr;
  const surface::FaceCollider* collider = nullptr;
  std::uint64_t landed = 0, ever_inside = 0;
  double seconds = 0.0;  // what solving it took (wall clock: FluidTimings only, never state)
  // The face's lowest point along `lowest_down`, where this stage searched it (a drop was
  // falling), for Face::revision `lowest_revision`: the surface stage's removal floor takes it
  // from here this tick instead of posing the collider for the face a second time (each thread
  // keeps one pose, and faces in different expressions would each be posed by both stages).
  bool has_lowest = false;
  float lowest = 0.0f;
  glm::vec3 lowest_down{0.0f};
  std::uint64_t lowest_revision = 0;
};

// A face's particles in the Particle storage: positions first .. first + count − 1 when the
// storage is grouped by face (as the SPH stage keeps it), else index[0 .. count − 1].
struct FaceParticles {
  const std::uint32_t* index = nullptr;
  std::uint32_t first = 0, count = 0;
  [[nodiscard]] std::uint32_t operator[](std::size_t k) const {
    return index != nullptr ? index[k] : first + static_cast<std::uint32_t>(k);
  }
  [[nodiscard]] std::size_t size() const { return count; }
};

struct FluidParticleGroup {
  Entity face{};
  std::uint32_t begin = 0, end = 0;  // storage positions, or positions in FluidScratch::members
};

// One face's share of the surface constraint: what it decided, applied and merged into FluidStats
// in group order after the threads join (removals become destroy commands in that order).
enum class Removal : std::uint8_t { lifetime, below, invalid, absorbed };
struct FluidSurfaceGroup {
  std::vector<std::pair<Entity, Removal>> removals;
  std::uint64_t detached = 0, ever_inside = 0;
  std::vector<std::string_view> left_region_names;  // first-seen order within the face
  std::vector<std::uint64_t> left_region_counts;
};

// Working memory of counting particles by face on the worker threads: each thread counts the runs
// of one contiguous share of the storage (the share its faces' particles mostly lie in).
struct FaceCountScratch {
  std::vector<std::vector<std::pair<Entity, std::uint32_t>>> shares;  // per share, by ascending face
  std::vector<std::uint8_t> grouped;                                  // per share
};

// Transient scratch of the fluid stages: one working set per worker thread (the world's, see
// xf/ecs/workers.hpp), the grouping of particles by face (made again by each stage: a system
// between them may add or remove particles), and one collider per face mesh (built on first use,
// kept: the shared_ptr holds the mesh, so a cached address can never be a different mesh).
struct FluidScratch {
  std::vector<FluidFaceScratch> per_thread;  // one per worker thread
  std::vector<FluidParticleGroup> groups;    // the first group_count are this stage's, by ascending face
  std::size_t group_count = 0;
  bool grouped = false;                      // the storage itself is grouped: no index needed
  std::vector<std::uint32_t> members;        // otherwise every particle's dense index, face after face
  std::vector<std::pair<Entity, std::uint32_t>> group_index;  // (grouping's own)
  FaceCountScratch counting;                                  // (the count's, on the threads)
  std::vector<std::vector<std::uint32_t>> misplaced;          // (the sort's: per face, the positions of its
                                                              // range holding another face's particle)

  [[nodiscard]] FaceParticles particles_of(std::size_t g) const {
    const FluidParticleGroup& r = groups[g];
    return {grouped ? nullptr : members.data() + r.begin, grouped ? r.begin : 0u, r.end - r.begin};
  }
  std::vector<FluidFaceGroup> faces;         // the SPH stage's view of each group
  std::vector<FluidSurfaceGroup> surface;    // the surface constraint's results per group
  std::vector<std::pair<std::shared_ptr<const FaceMesh>, std::shared_ptr<const surface::FaceCollider>>> colliders;

  // The pool's thread count (1 without a pool), with a working set in per_thread for each.
  unsigned prepare_threads(const jobs::WorkerPool* pool) {
    const unsigned threads = pool != nullptr ? pool->threads() : 1u;
    if (per_thread.size() < threads) per_thread.resize(threads);
    return threads;
  }
};

// The entry of face f in a (face, value) list kept by ascending face, inserted with 0 when new (a
// handful of faces: a sorted vector).
std::pair<Entity, std::uint32_t>& face_entry(std::vector<std::pair<Entity, std::uint32_t>>& by_face, Entity f);
// Alive particles per face into `counts`, by ascending face, in one pass; returns whether the
// storage is grouped by face (each face's particles one run, the runs by ascending face). With a
// pool (and enough particles), each thread counts one contiguous share of the storage: the share
// that, in a grouped storage, holds its own faces' particles, which are then in its core's cache
// (see xf/ecs/workers.hpp). The counts are exact, so the same for any split.
bool count_particles_by_face(const std::vector<Particle>& particles,
                             std::vector<std::pair<Entity, std::uint32_t>>& counts, jobs::WorkerPool* pool = nullptr,
                             FaceCountScratch* scratch = nullptr);
// Groups the Particle storage by face into scratch.groups[0, group_count): faces in ascending
// entity order, storage order inside a face. One pass when the storage is grouped by face already
// (each face's particles a run, the runs by ascending face): then the groups are storage ranges;
// otherwise a second pass writes every particle's index into scratch.members.
void group_particles_by_face(const std::vector<Particle>& particles, FluidScratch& scratch,
                             jobs::WorkerPool* pool = nullptr);
// The same, after first grouping the storage itself by face, in place, so that each face's
// particles are contiguous: a thread working on one face then never writes a cache line another
// thread's face shares (but at the two ends), a face's particles are read as a stream, and no
// index of them is needed. Only particles outside their face's range move (each swapped straight
// into it), so a storage that emission and removal have only touched moves little; the order that
// results is a function of the state alone, as deterministic as the rest. A storage an owning
// group keeps in order is left as it is (and grouped through scratch.members). With a pool, the
// passes that read every particle run on the threads (each face's range read by the thread that
// takes the face): only the moves themselves are serial.
void sort_particles_by_face(Storage<Particle>& storage, FluidScratch& scratch, jobs::WorkerPool* pool = nullptr);

// The collider of a face mesh, built the first time a face wears it and kept in the scratch (call
// before the threads start: it may add one).
const surface::FaceCollider* collider_for(FluidScratch& scratch, const std::shared_ptr<const FaceMesh>& mesh);

// World gravity in a face's own space (the inverse of face_to_world's linear part; `g` itself when
// that part cannot be inverted). Both stages move and remove drops along it.
glm::vec3 face_gravity(const Face& face, glm::vec3 g);

// The stages (free functions, one per stage).
void emit_system(World& world);
void sph_step_system(World& world);
void surface_constraint_system(World& world);

// Registers Particle, FluidEmitter, Wetness, the resources above, and adds the three systems to
// the emit, sph_step and surface_constraint stages. The stages run on the world's worker threads
// (xf/ecs/workers.hpp), the same pool the expression stage uses: `threads` in all when given, else
// the pool the world has, else 2 (a game that installed its own pool keeps it). The count only
// changes speed: the results are bit-identical for any count. Needs install_core() first (clock,
// RNG).
void install_fluid(World& world, Schedule& schedule, const FluidSettings& settings = {}, unsigned threads = 0);

}  // namespace xf
