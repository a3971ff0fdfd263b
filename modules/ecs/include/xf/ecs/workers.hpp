#pragma once
// The world's worker threads: one xf::jobs::WorkerPool that every system of the world hands its
// work to (a transient resource, "workers"), instead of a pool per system. Besides not keeping
// idle threads per system, sharing it keeps data near the core that uses it: the pool deals
// items to threads in the same contiguous shares call after call, so stages that pass over the
// same faces in the same order (ascending entity) give each face to the same thread, tick after
// tick: the expression stage's thread writes a face's positions, and then simulates its drops
// (when the faces that move are the faces that have drops; otherwise the shares differ and only
// speed changes).
//
// One job runs at a time: a system's job must not start another on the pool (it throws), nor
// install another pool while the pool runs it.
// With a pool of its own per system, or positions written on the main thread, the other core
// would first fetch them from the core that wrote them (measured in tests/bench/fluid/README.md).
//
// The results of every system are bit-identical for any thread count: the pool only changes speed.
#include <memory>

#include <xf/jobs/worker_pool.hpp>

namespace xf {

class World;

struct Workers {
  std::shared_ptr<jobs::WorkerPool> pool;
};

// The world's pool with `threads` threads in all, the caller's included (0 counts as 1): the one
// it has when that has as many threads, else a new one (systems look it up every tick, so the next
// tick uses the new one).
jobs::WorkerPool& install_workers(World& world, unsigned threads);
// The world's pool, or null when none was installed (systems then run on the caller's thread).
[[nodiscard]] jobs::WorkerPool* workers(World& world);

}  // namespace xf
