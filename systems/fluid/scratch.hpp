#pragma once
// Private to the fluid stages: their working memory and what the SPH stage hands the surface stage.
#include <chrono>
#include <memory>
#include <utility>
#include <vector>

#include <components/face.hpp>
#include <components/particle.hpp>
#include <components/wetness.hpp>
#include <xf/ecs/workers.hpp>
#include <xf/surface/by_face.hpp>
#include <xf/surface/drops.hpp>

#include "systems/fluid/fluid.hpp"

namespace xf {

// Each face's lowest point along gravity where the sph_step stage searched it this tick (a drop was
// falling), for the face as it was then (mesh, revision). Written by sph_step only; the surface
// stage's removal floor reads it instead of searching again (a transient resource).
struct FaceLowestPoints {
  struct Entry {
    Entity face{};
    FaceMeshId mesh{};
    std::uint64_t revision = 0;
    surface::LowestPoint lowest;
  };
  std::vector<Entry> entries;  // by ascending face
  [[nodiscard]] const surface::LowestPoint* find(Entity face, const Face& now) const {
    for (const Entry& e : entries)
      if (e.face == face) return e.mesh == now.mesh && e.revision == now.revision ? &e.lowest : nullptr;
    return nullptr;
  }
};

// One face of a stage's grouping, resolved from the world before the threads start.
struct FaceJob {
  Entity entity{};
  surface::PosedFace face;  // mesh null: no usable face
  const Face* component = nullptr;
  Wetness* wet = nullptr;  // surface stage
  const surface::LowestPoint* known = nullptr;
  surface::StepResult step;  // sph stage
  double seconds = 0.0;      // the solve's wall clock (FluidTimings only)
};

// The stages' transient scratch ("fluid_scratch"): one workspace per worker thread, the grouping of
// particles by face (made by each stage: a system between them may add or remove particles), and
// one collider per face mesh (the shared_ptr holds the mesh, so a key can never be another mesh).
struct FluidScratch {
  std::vector<surface::Workspace> per_thread;
  surface::FaceGrouping<Entity> grouping;
  std::vector<FaceJob> faces;
  std::vector<surface::ConstrainResult> constrained;  // the surface stage's, per face (kept for capacity)
  std::vector<std::pair<std::shared_ptr<const FaceMesh>, std::shared_ptr<const surface::FaceCollider>>> colliders;

  unsigned prepare_threads(const jobs::WorkerPool* pool) {
    const unsigned threads = pool != nullptr ? pool->threads() : 1u;
    if (per_thread.size() < threads) per_thread.resize(threads);
    return threads;
  }
};

// Fills scratch.faces for the grouping's faces (the world is read only here, before the threads
// start): usable ones, with a mesh (and, if `whole`, positions for all its vertices), get it.
void resolve_faces(World& world, FluidScratch& scratch, bool whole);
void record_stage_ms(World& world, std::chrono::steady_clock::time_point started, double FluidTimings::*last,
                     double FluidTimings::*total);

}  // namespace xf
