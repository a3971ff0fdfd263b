#pragma once
// The blush stage: blood follows emotion per face region and becomes a per-vertex linear-sRGB skin
// colour, through xf::blush (the dynamics, the blending across regions, the shading by the spectral
// skin table). This file only ties it to the world.
//
//   xf::install_blush(world, schedule);      // components, resources, the "blush" system
//   world.add<xf::SkinTone>(npc, xf::skin_tone_preset(xf::Fitzpatrick::III));
//   // each tick: Emotion → SkinTone::regions → SkinColor::linear_rgb (one per mesh vertex)
//
// Reads: Face (mesh id), Emotion (optional: none means at rest), the FaceLibrary resource.
// Writes: SkinTone::regions, SkinColor (added on the first tick an entity has a Face and SkinTone).
#include <components/face.hpp>
#include <components/skin_color.hpp>
#include <components/skin_tone.hpp>
#include <xf/blush/shading.hpp>
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>

namespace xf {

void blush_system(World& world);

// Registers SkinTone ("SkinTone", state) and SkinColor ("SkinColor", transient), the "skin_table"
// and "blush_cache" resources, and adds blush_system to stage "blush" as "blush". Face (and
// Emotion, if characters feel anything) are registered by whoever owns them (the plugin); the world
// needs the core clock (install_core) and, for anything to be coloured, a FaceLibrary resource.
void install_blush(World& world, Schedule& schedule);

}  // namespace xf
