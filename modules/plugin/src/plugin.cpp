#include "xf/plugin/extreme_face.hpp"

#include <components/emotion.hpp>
#include <components/face.hpp>

namespace xf {

void install_extreme_face(World& world, Schedule& schedule, const ExtremeFaceConfig& config) {
  (void)schedule;
  install_core(world, config.seed, config.clock);
  world.register_component<Emotion>("Emotion");
  world.register_component<Face>("Face");
}

}  // namespace xf
