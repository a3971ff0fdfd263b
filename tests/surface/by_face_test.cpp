// Grouping drops by face (xf/surface/by_face.hpp), without a world: counting on the threads matches
// the serial count, and the in-place sort gives the serial reference order for any thread count.
#include <gtest/gtest.h>

#include <map>
#include <utility>
#include <vector>

#include <xf/jobs/worker_pool.hpp>
#include <xf/math/rng.hpp>
#include <xf/surface/by_face.hpp>

namespace {

using namespace xf;
using Key = std::uint32_t;
struct Drop {
  Key face = 0;
  std::uint32_t id = 0;
};

// Counting particles by face on the worker threads (each thread one contiguous share of the
// storage) gives the serial pass's counts and "grouped" answer for any thread count, where a run
// continues across a share boundary and where a face comes back after another's run there.
TEST(FaceGroups, CountingOnTheThreadsMatchesTheSerialCountAtEveryShareBoundary) {
  const Key a = 1, b = 2, c = 3;
  struct Layout {
    std::vector<std::pair<Key, std::size_t>> runs;
    bool grouped;
  };
  const std::vector<Layout> layouts = {
      {{{a, 3000}, {b, 7000}}, true},              // a share boundary inside b's run
      {{{a, 5000}, {b, 5000}}, true},              // a boundary where b's run starts
      {{{a, 3000}, {b, 2000}, {a, 5000}}, false},  // a comes back right at the 2-thread boundary
      {{{a, 4000}, {c, 10}, {b, 6000}}, false},    // c before b: runs out of face order
      {{{a, 9000}, {a, 1000}, {c, 3000}}, true},   // (two runs of a are one run)
  };
  for (const Layout& layout : layouts) {
    std::vector<Drop> drops;
    for (const auto& [face, count] : layout.runs)
      for (std::size_t i = 0; i < count; ++i) drops.push_back(Drop{face, 0});
    surface::FaceCounts<Key> serial;
    EXPECT_EQ(surface::count_by_face(drops, serial), layout.grouped);
    for (const unsigned threads : {2u, 3u, 4u}) {
      jobs::WorkerPool pool(threads);
      surface::CountScratch<Key> scratch;
      surface::FaceCounts<Key> shared;
      EXPECT_EQ(surface::count_by_face(drops, shared, &pool, &scratch), layout.grouped) << threads;
      EXPECT_EQ(shared, serial) << threads;
    }
  }
}

// The sort by face before 2026-12-22, one serial pass over every position (American flag sort):
// the order the state hash, the goldens and the SPH sums were made with, kept as the reference.
std::vector<std::size_t> reference_face_sort(std::vector<Key> faces) {
  std::vector<std::size_t> id(faces.size());
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = i;
  std::map<Key, std::pair<std::size_t, std::size_t>> range;  // face -> [begin, end)
  for (const Key f : faces) ++range[f].second;
  std::size_t begin = 0;
  for (auto& [f, r] : range) {
    r = {begin, begin + r.second};
    begin = r.second;
  }
  std::map<Key, std::size_t> next;
  for (const auto& [f, r] : range) next[f] = r.first;
  for (const auto& [face, r] : range) {
    std::size_t& at = next[face];
    while (at < r.second) {
      if (faces[at] == face) {
        ++at;
        continue;
      }
      const Key owner = faces[at];
      std::size_t& there = next[owner];
      while (faces[there] == owner) ++there;
      std::swap(faces[at], faces[there]);
      std::swap(id[at], id[there]);
      ++there;
    }
  }
  return id;
}

// The sort by face moves the same drops to the same places as the serial sort it replaced,
// whether its passes over the storage run on one thread or several: the order (which the state
// hash and the SPH sums follow) depends on the state alone, and is the one the goldens were made
// with.
TEST(FaceGroups, SortingByFaceGivesTheOrderOfTheSerialSortForAnyThreadCount) {
  std::vector<std::uint32_t> reference;
  for (const unsigned threads : {1u, 2u, 3u}) {
    Pcg32 rng = Pcg32::seeded(5);
    std::vector<Drop> drops;
    for (std::uint32_t i = 0; i < 9000; ++i) drops.push_back(Drop{rng.below(5), i});
    std::vector<Key> faces_before;
    for (const Drop& d : drops) faces_before.push_back(d.face);
    jobs::WorkerPool pool(threads);
    surface::FaceGrouping<Key> grouping;
    surface::sort_by_face(
        drops, true, [&drops](std::uint32_t x, std::uint32_t y) { std::swap(drops[x], drops[y]); }, grouping,
        threads > 1 ? &pool : nullptr);
    const std::vector<std::size_t> expected = reference_face_sort(faces_before);
    for (std::size_t i = 0; i < drops.size(); ++i) ASSERT_EQ(drops[i].id, expected[i]) << i;
    ASSERT_TRUE(grouping.grouped);
    std::vector<std::uint32_t> ids;
    for (const Drop& d : drops) ids.push_back(d.id);
    if (threads == 1)
      reference = ids;
    else
      EXPECT_EQ(ids, reference) << threads;
  }
}

}  // namespace
