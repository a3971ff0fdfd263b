// Grouping the particles by face, shared by the SPH and surface-constraint stages (faces never
// interact, so each face is one unit of work for a thread), and keeping the storage in that order.
#include <algorithm>
#include <numeric>

#include "systems/fluid/fluid.hpp"

namespace xf {

void group_particles_by_face(const std::vector<Particle>& particles, FluidScratch& scratch) {
  // A counting sort by face in two passes over the storage. The faces are found through a short
  // sorted index (a handful of faces; the last one is remembered, since particles of one face come
  // in runs: the whole face once the storage is sorted by face).
  std::vector<FluidParticleGroup>& groups = scratch.groups;
  std::vector<std::pair<Entity, std::uint32_t>>& index = scratch.group_index;  // face -> count, then next slot
  index.clear();
  auto entry = [&index](Entity f) -> std::uint32_t& {
    auto it = std::lower_bound(index.begin(), index.end(), f,
                               [](const std::pair<Entity, std::uint32_t>& e, Entity key) { return e.first < key; });
    if (it == index.end() || it->first != f) it = index.insert(it, {f, 0u});
    return it->second;
  };
  Entity last = null_entity;
  std::uint32_t* slot = nullptr;
  for (const Particle& p : particles) {
    if (slot == nullptr || p.face != last) {
      last = p.face;
      slot = &entry(p.face);  // (an insert moves the entries: the pointer is only kept along a run)
    }
    ++*slot;
  }
  // Ascending face order (a deterministic order that depends on the state only), storage order
  // inside a face: what a stable sort by face gives.
  if (groups.size() < index.size()) groups.resize(index.size());
  std::uint32_t begin = 0;
  for (std::size_t g = 0; g < index.size(); ++g) {
    const std::uint32_t count = index[g].second;
    groups[g] = {index[g].first, begin, begin + count};
    index[g].second = begin;  // from here on: where the face's next particle goes
    begin += count;
  }
  scratch.members.resize(particles.size());
  last = null_entity;
  slot = nullptr;
  for (std::uint32_t i = 0; i < particles.size(); ++i) {
    if (slot == nullptr || particles[i].face != last) {
      last = particles[i].face;
      slot = &entry(last);
    }
    scratch.members[(*slot)++] = i;
  }
  scratch.group_count = index.size();
}

void sort_particles_by_face(Storage<Particle>& storage, FluidScratch& scratch) {
  group_particles_by_face(storage.values(), scratch);
  std::vector<std::uint32_t>& members = scratch.members;
  bool in_order = true;
  for (std::uint32_t k = 0; k < members.size() && in_order; ++k) in_order = members[k] == k;
  // The grouping is the order wanted; a storage an owning group keeps in order refuses it, and the
  // grouping above then stands as it is.
  if (!in_order && storage.reorder(members)) std::iota(members.begin(), members.end(), 0u);
}

}  // namespace xf
