// Grouping the particles by face, shared by the SPH and surface-constraint stages (faces never
// interact, so each face is one unit of work for a thread), and keeping the storage in that order.
#include <algorithm>

#include "systems/fluid/fluid.hpp"

namespace xf {

std::pair<Entity, std::uint32_t>& face_entry(std::vector<std::pair<Entity, std::uint32_t>>& by_face, Entity f) {
  auto it = std::lower_bound(by_face.begin(), by_face.end(), f,
                             [](const std::pair<Entity, std::uint32_t>& e, Entity key) { return e.first < key; });
  if (it == by_face.end() || it->first != f) it = by_face.insert(it, {f, 0u});
  return *it;
}

bool count_particles_by_face(const std::vector<Particle>& particles, std::vector<std::pair<Entity, std::uint32_t>>& counts) {
  counts.clear();
  bool grouped = true;
  const std::size_t n = particles.size();
  // Run by run: the inner loop is one 8-byte compare per particle (this pass is serial, and both
  // stages make it every tick).
  for (std::size_t begin = 0; begin < n;) {
    const Entity face = particles[begin].face;
    std::size_t end = begin + 1;
    while (end < n && particles[end].face == face) ++end;
    grouped = grouped && (begin == 0 || particles[begin - 1].face < face);  // a new run, of a later face
    face_entry(counts, face).second += static_cast<std::uint32_t>(end - begin);
    begin = end;
  }
  return grouped;
}

namespace {

// The face index of the grouping (group_index, ascending faces): slot of face f. A handful of
// faces; the caller remembers the last one, since particles of one face come in runs.
class FaceSlots {
 public:
  explicit FaceSlots(std::vector<std::pair<Entity, std::uint32_t>>& index) : index_(index) {}
  std::uint32_t slot(Entity f) {
    if (f != last_ || !known_) {
      last_slot_ = static_cast<std::uint32_t>(&face_entry(index_, f) - index_.data());
      last_ = f;
      known_ = true;
    }
    return last_slot_;
  }

 private:
  std::vector<std::pair<Entity, std::uint32_t>>& index_;
  Entity last_ = null_entity;
  std::uint32_t last_slot_ = 0;
  bool known_ = false;
};

// Pass 1: counts per face into scratch.group_index and the groups' ranges (in ascending face
// order); returns whether the storage is grouped by face already.
bool count_by_face(const std::vector<Particle>& particles, FluidScratch& scratch) {
  std::vector<std::pair<Entity, std::uint32_t>>& index = scratch.group_index;
  const bool grouped = count_particles_by_face(particles, index);
  std::vector<FluidParticleGroup>& groups = scratch.groups;
  if (groups.size() < index.size()) groups.resize(index.size());
  std::uint32_t begin = 0;
  for (std::size_t g = 0; g < index.size(); ++g) {
    groups[g] = {index[g].first, begin, begin + index[g].second};
    begin += index[g].second;
  }
  scratch.group_count = index.size();
  return grouped;
}

// Pass 2 for a storage that is not grouped: every particle's index, face after face.
void index_by_face(const std::vector<Particle>& particles, FluidScratch& scratch) {
  std::vector<std::pair<Entity, std::uint32_t>>& index = scratch.group_index;
  for (std::size_t g = 0; g < scratch.group_count; ++g) index[g].second = scratch.groups[g].begin;  // next slot
  scratch.members.resize(particles.size());
  FaceSlots slots(index);
  for (std::uint32_t i = 0; i < particles.size(); ++i) scratch.members[index[slots.slot(particles[i].face)].second++] = i;
}

}  // namespace

void group_particles_by_face(const std::vector<Particle>& particles, FluidScratch& scratch) {
  scratch.grouped = count_by_face(particles, scratch);
  if (!scratch.grouped) index_by_face(particles, scratch);
}

void sort_particles_by_face(Storage<Particle>& storage, FluidScratch& scratch) {
  const std::vector<Particle>& particles = storage.values();
  scratch.grouped = count_by_face(particles, scratch);
  if (scratch.grouped) return;
  if (storage.owner_group != nullptr) {  // an owning group decides this storage's order
    index_by_face(particles, scratch);
    return;
  }
  // In place, face by face (American flag sort): the particle at a face's next unfilled position,
  // when it belongs to another face, is swapped to that face's next position that does not hold
  // one of its own, which is then filled.
  std::vector<std::pair<Entity, std::uint32_t>>& index = scratch.group_index;
  for (std::size_t g = 0; g < scratch.group_count; ++g) index[g].second = scratch.groups[g].begin;  // next unfilled
  FaceSlots slots(index);
  for (std::size_t g = 0; g < scratch.group_count; ++g) {
    std::uint32_t& next = index[g].second;
    const Entity face = scratch.groups[g].face;
    while (next < scratch.groups[g].end) {
      if (particles[next].face == face) {  // in place (most are): no lookup
        ++next;
        continue;
      }
      const std::uint32_t owner = slots.slot(particles[next].face);
      std::uint32_t& there = index[owner].second;
      const Entity owner_face = scratch.groups[owner].face;
      while (particles[there].face == owner_face) ++there;
      storage.swap_dense(next, there++);
    }
  }
  scratch.grouped = true;
}

}  // namespace xf
