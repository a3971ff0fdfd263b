// Grouping the particles by face, shared by the SPH and surface-constraint stages (faces never
// interact, so each face is one unit of work for a thread).
#include <algorithm>

#include "systems/fluid/fluid.hpp"

namespace xf {

void group_particles_by_face(const std::vector<Particle>& particles, FluidScratch& scratch) {
  // One pass over the storage: each particle's index goes to its face's list. The faces are found
  // through a short sorted index (a handful of faces; the last one is remembered, since particles
  // of one face often come in runs); the lists keep their capacity from tick to tick.
  std::vector<FluidParticleGroup>& groups = scratch.groups;
  std::vector<std::pair<Entity, std::uint32_t>>& index = scratch.group_index;  // face -> slot, ascending
  index.clear();
  Entity last = null_entity;
  std::vector<std::uint32_t>* members = nullptr;
  for (std::uint32_t i = 0; i < particles.size(); ++i) {
    const Entity f = particles[i].face;
    if (members == nullptr || f != last) {
      last = f;
      auto it = std::lower_bound(index.begin(), index.end(), f,
                                 [](const std::pair<Entity, std::uint32_t>& e, Entity key) { return e.first < key; });
      if (it == index.end() || it->first != f) {
        const auto slot = static_cast<std::uint32_t>(index.size());
        if (groups.size() <= slot) groups.emplace_back();
        groups[slot].face = f;
        groups[slot].members.clear();
        it = index.insert(it, {f, slot});
      }
      members = &groups[it->second].members;
    }
    members->push_back(i);
  }
  // Ascending face order (a deterministic order that depends on the state only), storage order
  // inside a face: what a stable sort by face gives.
  std::sort(groups.begin(), groups.begin() + static_cast<std::ptrdiff_t>(index.size()),
            [](const FluidParticleGroup& a, const FluidParticleGroup& b) { return a.face < b.face; });
  scratch.group_count = index.size();
}

}  // namespace xf
