#pragma once
// The expression stage. For every entity with an AuPose: the Emotion it feels (if any) and the AUs
// set by hand become AU targets; each AU moves along its onset -> apex -> offset envelope; the
// autonomic blink is added; the combination rules settle conflicts. Where the entity also has a
// Face whose mesh is in the FaceLibrary, the AU intensities become morph weights and the mesh is
// deformed: positions and area-weighted normals are rebuilt only where weights changed,
// previous_positions holds the positions at the start of the tick, and revision is bumped when
// positions change.
//
// Reads: Emotion, AuPose, clock, FaceLibrary, FacsLibrary. Writes: AuPose, Face, the RNG (blinks).
#include <components/face.hpp>
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>
#include <xf/facs/expression.hpp>

namespace xf {

void expression_system(World& world);

// Registers AuPose ("AuPose", state), Emotion and Face if nobody has yet, the FacsLibrary resource
// (transient: data, not state; keeps an existing one), the expression runtime cache (transient),
// and adds expression_system to stage "expression". Needs install_core() (clock, RNG) first.
void install_expression(World& world, Schedule& schedule);

// Gives an entity that has a Face an AuPose (rest pose) if it lacks one; returns it.
AuPose& ensure_au_pose(World& world, Entity e);

}  // namespace xf
