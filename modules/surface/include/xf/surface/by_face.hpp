#pragma once
// Drops grouped by the face they belong to (faces never interact, so each face is one unit of work
// for a thread), and a drop storage kept in that order. Templates over the drop record: any struct
// with a `face` key ordered by <. No ECS: a storage's reordering is the caller's swap.
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include <xf/jobs/worker_pool.hpp>

#include "xf/surface/drops.hpp"

namespace xf::surface {

template <class Key>
using FaceCounts = std::vector<std::pair<Key, std::uint32_t>>;  // by ascending face

// The entry of face f in a by-face list, inserted with 0 when new (a handful of faces: sorted vector).
template <class Key>
std::pair<Key, std::uint32_t>& face_entry(FaceCounts<Key>& by_face, Key f) {
  auto it = std::lower_bound(by_face.begin(), by_face.end(), f,
                             [](const std::pair<Key, std::uint32_t>& e, const Key& key) { return e.first < key; });
  if (it == by_face.end() || it->first != f) it = by_face.insert(it, {f, 0u});
  return *it;
}

// Working memory of counting on the threads: each thread counts one contiguous share.
template <class Key>
struct CountScratch {
  std::vector<FaceCounts<Key>> shares;
  std::vector<std::uint8_t> grouped;
};

// The grouping of a drop storage by face: groups[0, group_count) by ascending face, storage order
// inside a face; storage ranges when `grouped` (each face one run), else ranges of `members`.
template <class Key>
struct FaceGrouping {
  struct Group {
    Key face{};
    std::uint32_t begin = 0, end = 0;
  };
  std::vector<Group> groups;
  std::size_t group_count = 0;
  bool grouped = false;
  std::vector<std::uint32_t> members;
  FaceCounts<Key> index;
  CountScratch<Key> counting;
  std::vector<std::vector<std::uint32_t>> misplaced;  // the sort's: per face, foreign positions in its range

  template <class P>
  [[nodiscard]] DropRange<P> drops_of(std::size_t g, std::vector<P>& storage) const {
    const Group& r = groups[g];
    return {storage.data(), grouped ? nullptr : members.data() + r.begin, grouped ? r.begin : 0u, r.end - r.begin};
  }
};

namespace detail {

// The runs of [begin, end) counted by face; whether each run is of a later face than the drop before.
template <class P, class Key>
bool count_runs(const std::vector<P>& drops, std::size_t begin, std::size_t end, FaceCounts<Key>& counts) {
  counts.clear();
  bool grouped = true;
  for (std::size_t first = begin; first < end;) {
    const Key face = drops[first].face;
    std::size_t last = first + 1;
    while (last < end && drops[last].face == face) ++last;
    grouped = grouped && (first == 0 || drops[first - 1].face <= face);
    face_entry(counts, face).second += static_cast<std::uint32_t>(last - first);
    first = last;
  }
  return grouped;
}

// Slot of face f in an index (the last one remembered: drops of one face come in runs).
template <class Key>
class FaceSlots {
 public:
  explicit FaceSlots(FaceCounts<Key>& index) : index_(index) {}
  std::uint32_t slot(Key f) {
    if (!known_ || f != last_) {
      last_slot_ = static_cast<std::uint32_t>(&face_entry(index_, f) - index_.data());
      last_ = f;
      known_ = true;
    }
    return last_slot_;
  }

 private:
  FaceCounts<Key>& index_;
  Key last_{};
  std::uint32_t last_slot_ = 0;
  bool known_ = false;
};

}  // namespace detail

// Drops per face into `counts` in one pass; returns whether the storage is grouped by face. With a
// pool and enough drops each thread counts one contiguous share (the same counts for any split).
template <class P, class Key>
bool count_by_face(const std::vector<P>& drops, FaceCounts<Key>& counts, jobs::WorkerPool* pool = nullptr,
                   CountScratch<Key>* scratch = nullptr) {
  const std::size_t n = drops.size();
  constexpr std::size_t min_share = 2048;  // below that, the hand-off costs more than the pass
  const std::size_t shares =
      pool != nullptr && scratch != nullptr ? std::min<std::size_t>(pool->threads(), n / min_share) : 1;
  if (shares <= 1) return detail::count_runs(drops, 0, n, counts);
  if (scratch->shares.size() < shares) scratch->shares.resize(shares);
  scratch->grouped.assign(shares, 1);
  pool->for_items(shares, [&](std::size_t t, unsigned) {
    scratch->grouped[t] = detail::count_runs(drops, n * t / shares, n * (t + 1) / shares, scratch->shares[t]) ? 1 : 0;
  });
  counts.clear();
  bool grouped = true;
  for (std::size_t t = 0; t < shares; ++t) {
    grouped = grouped && scratch->grouped[t] != 0;
    for (const auto& [face, count] : scratch->shares[t]) face_entry(counts, face).second += count;
  }
  return grouped;
}

namespace detail {

template <class P, class Key>
bool count_groups(const std::vector<P>& drops, FaceGrouping<Key>& g, jobs::WorkerPool* pool) {
  const bool grouped = count_by_face(drops, g.index, pool, &g.counting);
  if (g.groups.size() < g.index.size()) g.groups.resize(g.index.size());
  std::uint32_t begin = 0;
  for (std::size_t k = 0; k < g.index.size(); ++k) {
    g.groups[k] = {g.index[k].first, begin, begin + g.index[k].second};
    begin += g.index[k].second;
  }
  g.group_count = g.index.size();
  return grouped;
}

template <class P, class Key>
void index_groups(const std::vector<P>& drops, FaceGrouping<Key>& g) {
  for (std::size_t k = 0; k < g.group_count; ++k) g.index[k].second = g.groups[k].begin;  // next slot
  g.members.resize(drops.size());
  FaceSlots<Key> slots(g.index);
  for (std::uint32_t i = 0; i < drops.size(); ++i) g.members[g.index[slots.slot(drops[i].face)].second++] = i;
}

}  // namespace detail

// Groups the drops by face (one pass when the storage is grouped already, else a second for members).
template <class P, class Key>
void group_by_face(const std::vector<P>& drops, FaceGrouping<Key>& g, jobs::WorkerPool* pool = nullptr) {
  g.grouped = detail::count_groups(drops, g, pool);
  if (!g.grouped) detail::index_groups(drops, g);
}

// The same after first grouping the storage itself by face, in place (American flag sort: only drops
// outside their face's range move, each swapped straight into it, through swap(a, b)), so that a
// thread's face shares no cache lines with another's. The order is a function of the state alone.
// `may_reorder` false (an owning group keeps the order): grouped through members instead.
template <class P, class Key, class Swap>
void sort_by_face(const std::vector<P>& drops, bool may_reorder, Swap swap, FaceGrouping<Key>& g,
                  jobs::WorkerPool* pool = nullptr) {
  g.grouped = detail::count_groups(drops, g, pool);
  if (g.grouped) return;
  if (!may_reorder) {
    detail::index_groups(drops, g);
    return;
  }
  // Each face's foreign positions, listed on the thread that takes the face; only those move.
  const std::size_t groups = g.group_count;
  if (g.misplaced.size() < groups) g.misplaced.resize(groups);
  jobs::for_items(pool, groups, [&](std::size_t k, unsigned) {
    std::vector<std::uint32_t>& list = g.misplaced[k];
    list.clear();
    const Key face = g.groups[k].face;
    for (std::uint32_t q = g.groups[k].begin; q < g.groups[k].end; ++q)
      if (drops[q].face != face) list.push_back(q);
  });
  FaceCounts<Key>& index = g.index;
  for (std::size_t k = 0; k < groups; ++k) index[k].second = 0;  // each face's next unfilled: in its list
  detail::FaceSlots<Key> slots(index);
  for (std::size_t k = 0; k < groups; ++k) {
    const std::vector<std::uint32_t>& list = g.misplaced[k];
    const Key face = g.groups[k].face;
    for (std::uint32_t& next = index[k].second; next < list.size();) {
      const std::uint32_t at = list[next];
      if (drops[at].face == face) {  // filled by an earlier face's move
        ++next;
        continue;
      }
      const std::uint32_t owner = slots.slot(drops[at].face);
      std::uint32_t& there = index[owner].second;
      if (there >= g.misplaced[owner].size())
        throw std::logic_error("xf::surface::sort_by_face: counts and ranges disagree");
      swap(at, g.misplaced[owner][there++]);
    }
  }
  g.grouped = true;
}

}  // namespace xf::surface
