#include "systems/expression/expression_system.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

#include <components/au_pose.hpp>
#include <components/detail.hpp>
#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/sanitize.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/workers.hpp>
#include <xf/math/rng.hpp>

namespace xf {

namespace {

// A face the expression stage deforms this tick, with its pose and its mesh's rig.
struct FaceToDeform {
  Entity entity;
  const AuPose* pose;
  Face* face;
  const facs::FaceRig* rig;
  bool deform;  // false: a far face between its updates (components/detail.hpp), only kept still
};

// Transient per-world cache: per mesh, the compiled rig; per entity, the deformation working state
// (triangle normals) and which Face revision previous_positions was last synced to. Never state:
// after a snapshot restore it is rebuilt by a full deform, which gives the same bits as the
// incremental path (see xf/facs/deform.hpp).
struct ExpressionRuntime {
  struct MeshEntry {
    const FaceMesh* mesh = nullptr;
    std::uint64_t rig_revision = 0;
    std::unique_ptr<facs::FaceRig> rig;
  };
  struct EntityEntry {
    bool used = false;
    std::uint32_t generation = 0;
    FaceMeshId mesh = invalid_face_mesh;
    std::uint64_t synced_revision = 0;   // previous_positions == positions as of this revision
    std::uint64_t written_revision = 0;  // revision this system last wrote (state matches `deform`)
    std::vector<float> written_weights;  // and the weights (a restored snapshot may differ at the same revision)
    facs::DeformState deform;
  };
  std::vector<MeshEntry> meshes;
  std::vector<EntityEntry> entities;
  std::vector<FaceToDeform> todo;  // this tick's faces (kept: no allocation per tick)
};

const facs::FaceRig& rig_for(ExpressionRuntime& rt, const facs::FacsLibrary& lib, const FaceMesh& mesh, FaceMeshId id) {
  if (rt.meshes.size() <= id) rt.meshes.resize(id + 1);
  auto& m = rt.meshes[id];
  if (!m.rig || m.mesh != &mesh || m.rig_revision != lib.rig_revision) {
    m.rig = std::make_unique<facs::FaceRig>(facs::FaceRig::build(mesh, lib));
    m.mesh = &mesh;
    m.rig_revision = lib.rig_revision;
  }
  return *m.rig;
}

// One face's deformation for this tick; touches only the face and its own runtime entry (the
// faces run on the worker threads).
void deform_face(ExpressionRuntime::EntityEntry& rec, const facs::FaceRig& rig, const FaceMesh& mesh, Entity e,
                 const AuPose& pose, Face& face) {
  const bool fresh = !rec.used || rec.generation != e.generation || rec.mesh != face.mesh ||
                     rec.written_revision != face.revision || rec.written_weights != face.morph_weights ||
                     !rec.deform.valid_for(rig.deform);
  if (fresh) {
    rec = {};
    rec.used = true;
    rec.generation = e.generation;
    rec.mesh = face.mesh;
    rec.synced_revision = face.revision + 1;  // unknown: force a sync below
  }
  // previous_positions = positions at the start of this tick. Copied only when positions changed
  // since the last copy (or when we cannot know), so a face at rest costs nothing.
  if (rec.synced_revision != face.revision || face.previous_positions.size() != face.positions.size()) {
    face.previous_positions = face.positions;
    rec.synced_revision = face.revision;
  }
  const bool moved = facs::pose_face(mesh, rig, rec.deform, pose.intensity, face, fresh);
  if (moved) {
    ++face.revision;
    if (face.previous_positions.size() != face.positions.size()) face.previous_positions = face.positions;
  }
  rec.written_revision = face.revision;
  rec.written_weights = face.morph_weights;
}

// A face left as it is this tick: the skin does not move, so previous_positions catches up with
// positions (the fluid stages carry drops by their difference).
void hold_still(ExpressionRuntime::EntityEntry& rec, Face& face) {
  if (rec.used && rec.synced_revision == face.revision && face.previous_positions.size() == face.positions.size())
    return;
  face.previous_positions = face.positions;
  rec.synced_revision = face.revision;
}

}  // namespace

void expression_system(World& world) {
  const FixedClock& clk = clock(world);
  const std::int64_t t0 = static_cast<std::int64_t>(clk.tick) * clk.tick_ns;
  const std::int64_t t1 = t0 + clk.tick_ns;
  auto& lib = world.resource<facs::FacsLibrary>();
  auto& rt = world.resource<ExpressionRuntime>();
  auto& rng = world.resource<Pcg32>();
  const FaceLibrary* faces = world.try_resource<FaceLibrary>();

  // The poses step in storage order on this thread: they draw from the one world RNG.
  std::vector<FaceToDeform>& todo = rt.todo;
  const bool have_detail = world.is_registered<Detail>();  // the plugin registers it; a bare world may not
  todo.clear();
  world.view<AuPose>().each([&](Entity e, AuPose& pose) {
    // Gameplay may write anything into AuPose and Emotion: made sane before use (components/sanitize.hpp).
    sanitize(pose);
    Emotion* emotion = world.try_get<Emotion>(e);
    if (emotion) sanitize(*emotion);
    facs::step_pose(lib, pose, emotion, t0, t1, rng);
    if (!faces) return;
    Face* face = world.try_get<Face>(e);
    if (face == nullptr || face->mesh >= faces->meshes.size() || !faces->meshes[face->mesh]) return;  // AUs only
    const bool due = !have_detail || full_update_due(world.try_get<Detail>(e), e, clk.tick);
    todo.push_back({e, &pose, face, &rig_for(rt, lib, *faces->meshes[face->mesh], face->mesh), due});
    if (rt.entities.size() <= e.index) rt.entities.resize(e.index + 1);
  });
  // The faces deform independently (each writes only its own Face and runtime entry), on the
  // world's workers, by ascending entity as the fluid stages take them: each face goes to the
  // thread that then simulates its drops, its positions still in that core's cache (see
  // xf/ecs/workers.hpp). The same bits for any thread count.
  std::sort(todo.begin(), todo.end(), [](const FaceToDeform& a, const FaceToDeform& b) { return a.entity < b.entity; });
  jobs::for_items(workers(world), todo.size(), [&](std::size_t k, unsigned) {
    const FaceToDeform& f = todo[k];
    if (!f.deform) {
      hold_still(rt.entities[f.entity.index], *f.face);
      return;
    }
    deform_face(rt.entities[f.entity.index], *f.rig, *faces->meshes[f.face->mesh], f.entity, *f.pose, *f.face);
  });
}

void install_expression(World& world, Schedule& schedule) {
  if (!world.has_resource<FixedClock>() || !world.has_resource<Pcg32>())
    throw std::logic_error("xf::install_expression: call install_core() first (the clock and the RNG)");
  if (!world.is_registered<Emotion>()) world.register_component<Emotion>("Emotion");
  if (!world.is_registered<Face>()) world.register_component<Face>("Face");
  if (!world.is_registered<AuPose>()) world.register_component<AuPose>("AuPose");
  if (!world.has_resource<facs::FacsLibrary>())
    world.set_resource<facs::FacsLibrary>("facs_library", facs::FacsLibrary{});
  world.set_resource<ExpressionRuntime>("expression_runtime", ExpressionRuntime{});
  schedule.add_system(stage::expression, "expression", &expression_system);
}

AuPose& ensure_au_pose(World& world, Entity e) {
  if (AuPose* p = world.try_get<AuPose>(e)) return *p;
  return world.add<AuPose>(e);
}

}  // namespace xf
