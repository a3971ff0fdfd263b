#include <xf/ecs/workers.hpp>

#include "systems/fluid/fluid.hpp"

namespace xf {

void record_stage_ms(World& world, std::chrono::steady_clock::time_point started, double FluidTimings::*last,
                     double FluidTimings::*total) {
  if (auto* t = world.try_resource<FluidTimings>()) {
    t->*last = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    t->*total += t->*last;
  }
}

void install_fluid(World& world, Schedule& schedule, const FluidSettings& settings, unsigned threads) {
  if (!world.is_registered<Particle>()) world.register_component<Particle>("Particle");
  if (!world.is_registered<FluidEmitter>()) world.register_component<FluidEmitter>("FluidEmitter");
  if (!world.is_registered<Wetness>()) world.register_component<Wetness>("Wetness");
  world.set_resource<FluidSettings>("fluid_settings", settings, Persistence::state);
  world.set_resource<FluidStats>("fluid_stats", FluidStats{}, Persistence::state);
  world.set_resource<FluidTimings>("fluid_timings", FluidTimings{}, Persistence::transient);
  if (threads != 0 || workers(world) == nullptr) install_workers(world, threads != 0 ? threads : 2u);
  world.set_resource<FluidScratch>("fluid_scratch", FluidScratch{}, Persistence::transient);
  schedule.add_system(stage::emit, "emit_system", &emit_system);
  schedule.add_system(stage::sph_step, "sph_step_system", &sph_step_system);
  schedule.add_system(stage::surface_constraint, "surface_constraint_system", &surface_constraint_system);
}

}  // namespace xf
