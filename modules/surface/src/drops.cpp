#include "xf/surface/drops.hpp"

namespace xf::surface {

float self_density(const fluid::SphParams& p) {
  return p.particle_mass * fluid::Kernels::make(p.support_radius).poly6_w(0.0f);
}

std::size_t Workspace::bytes() const {
  std::size_t b = 0;
  for (const std::vector<float>* v : {&nx, &ny, &nz}) b += v->capacity() * sizeof(float);
  return b + state.capacity() * sizeof(DropState) + falling_from.capacity() * sizeof(glm::vec3) +
         collider_boxes.bytes() + posed_weights.capacity() * sizeof(float) + solver.scratch_bytes();
}

const PosedBoxes& Workspace::posed_boxes(const FaceCollider& collider, const std::vector<float>& weights) {
  if (posed_collider != &collider || posed_weights != weights) {
    collider.pose(weights, collider_boxes);
    posed_collider = &collider;
    posed_weights = weights;
    lowest.down = glm::vec3(0.0f);
  }
  return collider_boxes;
}

float Workspace::lowest_along(const PosedFace& face, glm::vec3 down) {
  const PosedBoxes& boxes = posed_boxes(*face.collider, *face.weights);
  if (down != lowest.down || down == glm::vec3(0.0f)) {
    lowest.height = face.collider->lowest_along(*face.mesh, *face.positions, boxes, down);
    lowest.down = down;
  }
  return lowest.height;
}

void dry(std::vector<float>& wetness, float keep, float dry_below) {
  for (float& v : wetness) {
    v *= keep;
    v = v < dry_below ? 0.0f : v;
  }
}

}  // namespace xf::surface
