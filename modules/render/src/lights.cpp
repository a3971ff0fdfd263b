#include "xf/render/lights.hpp"

namespace xf::render {

LightRig three_point_rig() {
  LightRig rig;
  rig.lights[0] = {glm::normalize(glm::vec3(0.55f, 0.45f, 0.75f)), glm::vec3(1.00f, 0.93f, 0.84f) * 1.3f};    // key
  rig.lights[1] = {glm::normalize(glm::vec3(-0.75f, 0.05f, 0.60f)), glm::vec3(0.78f, 0.85f, 1.00f) * 0.45f};  // fill
  rig.lights[2] = {glm::normalize(glm::vec3(-0.30f, 0.65f, -0.70f)), glm::vec3(1.00f, 1.00f, 1.00f) * 1.2f};  // rim
  return rig;
}

}  // namespace xf::render
