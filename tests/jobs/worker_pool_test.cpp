// xf::jobs::WorkerPool: every item is run once whatever the thread count and block size, and an
// exception in a block reaches the caller.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "xf/jobs/worker_pool.hpp"

namespace {

using xf::jobs::WorkerPool;

TEST(WorkerPoolTest, EveryItemRunsExactlyOnceForAnyThreadCountAndBlockSize) {
  for (const unsigned threads : {1u, 2u, 3u, 5u}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (const std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
      for (const std::size_t block : {std::size_t{1}, std::size_t{3}, std::size_t{64}}) {
        std::vector<std::atomic<int>> runs(count);
        pool.for_blocks(count, block, [&](std::size_t b, std::size_t e) {
          EXPECT_LE(e - b, block);
          for (std::size_t i = b; i < e; ++i) runs[i].fetch_add(1);
        });
        for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << threads << " " << count << " " << block;
      }
      std::vector<std::atomic<int>> items(count);
      std::atomic<bool> thread_in_range{true};
      pool.for_items(count, [&](std::size_t i, unsigned thread) {
        items[i].fetch_add(1);
        if (thread >= threads) thread_in_range = false;
      });
      for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(items[i].load(), 1) << threads << " " << count;
      EXPECT_TRUE(thread_in_range) << "for_items' thread index is in [0, threads())";
    }
  }
}

// An exception in a block, on whichever thread ran it, reaches the caller once every block has
// run (not std::terminate from a worker, not an unwinding caller while workers still use the job),
// as the first throwing block's in block order for any thread count; the pool works afterwards.
TEST(WorkerPoolTest, AnExceptionInABlockReachesTheCallerAsTheFirstBlocksOne) {
  for (const unsigned threads : {1u, 2u, 3u}) {
    WorkerPool pool(threads);
    std::vector<int> ran(100, 0);
    try {
      pool.for_blocks(1000, 10, [&](std::size_t b, std::size_t e) {
        ran[b / 10] = 1;
        if (b == 300 || b == 700 || b == 710) throw std::runtime_error("block at " + std::to_string(b));
        (void)e;
      });
      ADD_FAILURE() << "no exception on " << threads << " thread(s)";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "block at 300") << threads;
    }
    EXPECT_EQ(std::count(ran.begin(), ran.end(), 1), 100) << "every block ran, " << threads;
    EXPECT_THROW(pool.for_items(8,
                                [](std::size_t item, unsigned) {
                                  if (item == 5) throw std::length_error("item 5");
                                }),
                 std::length_error);
    std::vector<int> after(64, 0);
    pool.for_items(after.size(), [&](std::size_t item, unsigned) { after[item] = static_cast<int>(item); });
    for (std::size_t i = 0; i < after.size(); ++i) EXPECT_EQ(after[i], static_cast<int>(i)) << threads;
  }
}

// One job at a time: a job that starts another on its own pool is refused with a clear error (it
// would overwrite the running job's blocks), reaching the caller like any block's exception; the
// pool works afterwards.
TEST(WorkerPoolTest, AJobStartedFromInsideAJobIsAClearError) {
  for (const unsigned threads : {1u, 2u, 3u}) {
    WorkerPool pool(threads);
    EXPECT_THROW(pool.for_items(4, [&](std::size_t, unsigned) { pool.for_items(2, [](std::size_t, unsigned) {}); }),
                 std::logic_error)
        << threads;
    std::vector<std::atomic<int>> runs(16);
    pool.for_items(runs.size(), [&](std::size_t i, unsigned) { runs[i].fetch_add(1); });
    for (const auto& r : runs) EXPECT_EQ(r.load(), 1) << threads;
  }
}

// Without a pool (or with one thread) the blocks run in order on the caller, with the pool's
// handling of exceptions: every block runs, then the first block's exception is rethrown, so a
// throwing block leaves the same state whatever the thread count.
TEST(WorkerPoolTest, TheSerialFallbackRunsEveryBlockAndRethrowsTheFirstBlocksException) {
  for (const unsigned threads : {0u, 1u, 2u}) {
    WorkerPool pool(threads == 0 ? 1u : threads);
    WorkerPool* used = threads == 0 ? nullptr : &pool;
    std::vector<int> ran(10, 0);
    try {
      xf::jobs::for_blocks(used, 100, 10, [&](std::size_t b, std::size_t) {
        ran[b / 10] = 1;
        if (b == 30 || b == 70) throw std::runtime_error("block at " + std::to_string(b));
      });
      ADD_FAILURE() << "no exception, " << threads;
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "block at 30") << threads;
    }
    EXPECT_EQ(std::count(ran.begin(), ran.end(), 1), 10) << threads;
    std::vector<int> items(6, 0);
    EXPECT_THROW(xf::jobs::for_items(used, items.size(),
                                     [&](std::size_t i, unsigned) {
                                       items[i] = 1;
                                       if (i == 2) throw std::length_error("item 2");
                                     }),
                 std::length_error);
    EXPECT_EQ(std::count(items.begin(), items.end(), 1), 6) << threads;
  }
}

}  // namespace
