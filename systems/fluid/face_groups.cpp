// Grouping the particles by face, shared by the SPH and surface-constraint stages (faces never
// interact, so each face is one unit of work for a thread), and keeping the storage in that order.
#include <algorithm>
#include <stdexcept>

#include "systems/fluid/fluid.hpp"

namespace xf {

std::pair<Entity, std::uint32_t>& face_entry(std::vector<std::pair<Entity, std::uint32_t>>& by_face, Entity f) {
  auto it = std::lower_bound(by_face.begin(), by_face.end(), f,
                             [](const std::pair<Entity, std::uint32_t>& e, Entity key) { return e.first < key; });
  if (it == by_face.end() || it->first != f) it = by_face.insert(it, {f, 0u});
  return *it;
}

namespace {

// The runs of [begin, end) counted into `counts` (by ascending face); whether they keep the
// storage grouped: each run is of a later face than the particle before it. A share's first run
// may continue the previous share's last one (the same face), which keeps it grouped too.
bool count_runs(const std::vector<Particle>& particles, std::size_t begin, std::size_t end,
                std::vector<std::pair<Entity, std::uint32_t>>& counts) {
  counts.clear();
  bool grouped = true;
  // Run by run: the inner loop is one 8-byte compare per particle.
  for (std::size_t first = begin; first < end;) {
    const Entity face = particles[first].face;
    std::size_t last = first + 1;
    while (last < end && particles[last].face == face) ++last;
    grouped = grouped && (first == 0 || particles[first - 1].face <= face);
    face_entry(counts, face).second += static_cast<std::uint32_t>(last - first);
    first = last;
  }
  return grouped;
}

}  // namespace

bool count_particles_by_face(const std::vector<Particle>& particles,
                             std::vector<std::pair<Entity, std::uint32_t>>& counts, jobs::WorkerPool* pool,
                             FaceCountScratch* scratch) {
  const std::size_t n = particles.size();
  // A few thousand particles at least per share: below that the hand-off costs more than the pass.
  constexpr std::size_t min_share = 2048;
  const std::size_t shares =
      pool != nullptr && scratch != nullptr ? std::min<std::size_t>(pool->threads(), n / min_share) : 1;
  if (shares <= 1) return count_runs(particles, 0, n, counts);
  // Shares in storage order; with as many shares as threads the pool deals share t to thread t
  // (unless that one is late), the thread that takes the faces whose particles it holds.
  if (scratch->shares.size() < shares) scratch->shares.resize(shares);
  scratch->grouped.assign(shares, 1);
  pool->for_items(shares, [&](std::size_t t, unsigned) {
    scratch->grouped[t] = count_runs(particles, n * t / shares, n * (t + 1) / shares, scratch->shares[t]) ? 1 : 0;
  });
  counts.clear();
  bool grouped = true;
  for (std::size_t t = 0; t < shares; ++t) {
    grouped = grouped && scratch->grouped[t] != 0;
    for (const auto& [face, count] : scratch->shares[t]) face_entry(counts, face).second += count;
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
bool count_by_face(const std::vector<Particle>& particles, FluidScratch& scratch, jobs::WorkerPool* pool) {
  std::vector<std::pair<Entity, std::uint32_t>>& index = scratch.group_index;
  const bool grouped = count_particles_by_face(particles, index, pool, &scratch.counting);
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

void group_particles_by_face(const std::vector<Particle>& particles, FluidScratch& scratch, jobs::WorkerPool* pool) {
  scratch.grouped = count_by_face(particles, scratch, pool);
  if (!scratch.grouped) index_by_face(particles, scratch);
}

void sort_particles_by_face(Storage<Particle>& storage, FluidScratch& scratch, jobs::WorkerPool* pool) {
  const std::vector<Particle>& particles = storage.values();
  scratch.grouped = count_by_face(particles, scratch, pool);
  if (scratch.grouped) return;
  if (storage.owner_group != nullptr) {  // an owning group decides this storage's order
    index_by_face(particles, scratch);
    return;
  }
  // In place, face by face (American flag sort): the particle at a face's next unfilled position,
  // when it belongs to another face, is swapped to that face's next position that does not hold
  // one of its own, which is then filled. The unfilled positions of each face's range are those
  // holding another face's particle at the start (a swap only ever writes a face's next unfilled
  // one), so they are listed first, each face's range read on the thread that takes the face,
  // and the moves then visit only them (emission and removal leave a few hundred a tick).
  const std::size_t groups = scratch.group_count;
  if (scratch.misplaced.size() < groups) scratch.misplaced.resize(groups);
  jobs::for_items(pool, groups, [&](std::size_t g, unsigned) {
    std::vector<std::uint32_t>& list = scratch.misplaced[g];
    list.clear();
    const Entity face = scratch.groups[g].face;
    for (std::uint32_t q = scratch.groups[g].begin; q < scratch.groups[g].end; ++q)
      if (particles[q].face != face) list.push_back(q);
  });
  std::vector<std::pair<Entity, std::uint32_t>>& index = scratch.group_index;
  for (std::size_t g = 0; g < groups; ++g) index[g].second = 0;  // each face's next unfilled: its place in the list
  FaceSlots slots(index);
  for (std::size_t g = 0; g < groups; ++g) {
    const std::vector<std::uint32_t>& list = scratch.misplaced[g];
    const Entity face = scratch.groups[g].face;
    for (std::uint32_t& next = index[g].second; next < list.size();) {
      const std::uint32_t at = list[next];
      if (particles[at].face == face) {  // filled by an earlier face's move
        ++next;
        continue;
      }
      const std::uint32_t owner = slots.slot(particles[at].face);
      std::uint32_t& there = index[owner].second;
      // (The counts guarantee a place: as many of the owner's particles are outside its range as
      // its range holds others'.)
      if (there >= scratch.misplaced[owner].size())
        throw std::logic_error("xf::sort_particles_by_face: counts and ranges disagree");
      storage.swap_dense(at, scratch.misplaced[owner][there++]);
    }
  }
  scratch.grouped = true;
}

}  // namespace xf
