#pragma once
// xf::jobs — the engine's worker threads: a small deterministic parallel-for that every system of
// a world shares (see xf/ecs/workers.hpp), so that a tick's stages hand out their work to the
// same threads. Work is cut into fixed blocks (a function of the item count
// only, never of the thread count), every block writes only its own items' slots, and each item's
// result is computed in a fixed order inside the item. So the results are bit-identical for any
// number of threads and any scheduling of blocks — the property the determinism tests check.
//
// Threads are kept alive between calls (the SPH step calls this several times per substep, and a
// thread start costs tens of microseconds); idle workers spin briefly, then sleep.
//
// Affinity: the blocks are dealt out in contiguous shares, thread t's share first to t (see
// Share). So two calls with the same count (and block) give each item to the same thread, unless
// another thread, done early, took it; calls with different counts share out differently. Systems
// that each pass over a world's faces in the same order (by ascending entity: the expression stage,
// then the fluid stages) thus find a face's data, written by the stage before, in the cache of the
// core that wrote it.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace xf::jobs {

class WorkerPool {
 public:
  // threads = total threads including the caller's; 0 or 1 runs everything on the caller.
  explicit WorkerPool(unsigned threads = 1);
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  ~WorkerPool();

  [[nodiscard]] unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1u; }

  // Calls fn(begin, end) over [0, count) in blocks of `block` items. Returns when all are done.
  // An exception fn throws, on any thread, is rethrown here on the caller's once every block has
  // run (the one of the first block that threw, in block order, whatever the thread count); the
  // pool stays usable. One job at a time: starting one from inside a job (or from a second thread
  // while one runs) throws std::logic_error; a job's own inner work takes no pool (nullptr).
  void for_blocks(std::size_t count, std::size_t block, const std::function<void(std::size_t, std::size_t)>& fn);
  // Calls fn(item, thread) for every item of [0, count), thread in [0, threads()) the index of the
  // thread running it (0 = the caller), so that each thread can work in scratch of its own. Which
  // thread gets which item varies from run to run: fn's results must not depend on `thread`.
  void for_items(std::size_t count, const std::function<void(std::size_t, unsigned)>& fn);

 private:
  using Job = std::function<void(std::size_t, std::size_t, unsigned)>;
  void run(std::size_t count, std::size_t block, const Job& job);
  void worker_loop(unsigned thread);
  void drain(unsigned thread);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<std::uint64_t> epoch_{0};
  // The blocks are dealt out in one contiguous share per thread (so consecutive passes over the
  // same items tend to find them in the same core's cache), and a thread that finishes its share
  // takes what is left of the others'. One cache line per share: the cursors are hot.
  struct alignas(64) Share {
    std::atomic<std::size_t> next{0};
    std::size_t end = 0;
  };
  std::vector<Share> shares_;
  std::atomic<unsigned> busy_{0};
  std::atomic<bool> running_{false};  // a job is running (see run)
  std::atomic<bool> stop_{false};
  const Job* job_ = nullptr;
  std::exception_ptr error_ = nullptr;  // what a block threw (under mutex_ while a job runs)
  std::size_t error_block_ = 0;
  std::size_t count_ = 0, block_ = 1, blocks_ = 0;
};

// Whether for_blocks(pool, count, block, ...) runs its blocks on the caller, one after the other
// in order (no pool, one thread, or a single block: not worth waking a worker for, e.g. a face
// with a few dozen drops).
inline bool runs_serially(const WorkerPool* pool, std::size_t count, std::size_t block) {
  return pool == nullptr || pool->threads() <= 1 || count <= block;
}

// The blocks of for_blocks one after the other on the caller, with the pool's handling of
// exceptions: every block runs, then the first block's exception is rethrown. So a throwing block
// leaves the same state whatever the thread count.
void for_blocks_on_caller(std::size_t count, std::size_t block,
                          const std::function<void(std::size_t, std::size_t)>& fn);

// Serial fallback when no pool is given.
inline void for_blocks(WorkerPool* pool, std::size_t count, std::size_t block,
                       const std::function<void(std::size_t, std::size_t)>& fn) {
  if (!runs_serially(pool, count, block)) {
    pool->for_blocks(count, block, fn);
    return;
  }
  for_blocks_on_caller(count, block, fn);
}

// WorkerPool::for_items, or every item in order on the caller (thread 0) when runs_serially()
// says one item at a time is all there is to share (exceptions as for_blocks').
inline void for_items(WorkerPool* pool, std::size_t count, const std::function<void(std::size_t, unsigned)>& fn) {
  if (!runs_serially(pool, count, 1)) {
    pool->for_items(count, fn);
    return;
  }
  for_blocks_on_caller(count, 1, [&fn](std::size_t i, std::size_t) { fn(i, 0); });
}

}  // namespace xf::jobs
