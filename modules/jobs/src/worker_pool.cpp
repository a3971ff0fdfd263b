#include "xf/jobs/worker_pool.hpp"

#include <stdexcept>

namespace xf::jobs {

namespace {
// A few cycles of "still waiting" that leave the core's resources to the other hardware thread.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}
}  // namespace

WorkerPool::WorkerPool(unsigned threads) : shares_(threads > 1 ? threads : 1) {
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this, i] { worker_loop(i); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
    epoch_.fetch_add(1);
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void WorkerPool::drain(unsigned thread) {
  const std::size_t shares = shares_.size();
  for (std::size_t s = 0; s < shares; ++s) {
    Share& share = shares_[(thread + s) % shares];
    for (;;) {
      const std::size_t b = share.next.fetch_add(1, std::memory_order_relaxed);
      if (b >= share.end) break;
      const std::size_t begin = b * block_;
      const std::size_t end = begin + block_ < count_ ? begin + block_ : count_;
      try {
        (*job_)(begin, end, thread);
      } catch (...) {
        // Kept for run() to rethrow on the caller's thread (one escaping a worker's thread would
        // end the program, and the caller must not unwind while others still run the job): the
        // first block's in block order, so the error does not depend on the thread count.
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_ || b < error_block_) {
          error_ = std::current_exception();
          error_block_ = b;
        }
      }
    }
  }
}

void WorkerPool::worker_loop(unsigned thread) {
  std::uint64_t seen = 0;
  for (;;) {
    // Spin a little first: the SPH step issues its passes back to back.
    int spins = 0;
    while (epoch_.load(std::memory_order_acquire) == seen && spins < 20000) {
      ++spins;
      if (spins < 4096)
        cpu_relax();
      else
        std::this_thread::yield();
    }
    if (epoch_.load(std::memory_order_acquire) == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return epoch_.load() != seen; });
    }
    seen = epoch_.load(std::memory_order_acquire);
    if (stop_.load()) return;
    drain(thread);
    busy_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

void WorkerPool::for_blocks(std::size_t count, std::size_t block,
                            const std::function<void(std::size_t, std::size_t)>& fn) {
  run(count, block, [&fn](std::size_t b, std::size_t e, unsigned) { fn(b, e); });
}

void WorkerPool::for_items(std::size_t count, const std::function<void(std::size_t, unsigned)>& fn) {
  run(count, 1, [&fn](std::size_t b, std::size_t, unsigned thread) { fn(b, thread); });
}

void WorkerPool::run(std::size_t count, std::size_t block, const Job& job) {
  if (count == 0) return;
  if (block == 0) block = 1;
  // One job at a time: a second one (a job handing work to its own pool, or two threads sharing
  // one) would overwrite the running one's blocks. Refused before anything is touched.
  if (running_.exchange(true, std::memory_order_acq_rel))
    throw std::logic_error(
        "xf::jobs::WorkerPool: a job was started while another one runs (from inside a job, or "
        "from a second thread); hand a job's own work to no pool (nullptr) instead");
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &job;
    count_ = count;
    block_ = block;
    blocks_ = (count + block - 1) / block;
    const std::size_t shares = shares_.size();
    for (std::size_t t = 0; t < shares; ++t) {
      shares_[t].next.store(blocks_ * t / shares, std::memory_order_relaxed);
      shares_[t].end = blocks_ * (t + 1) / shares;
    }
    busy_.store(static_cast<unsigned>(workers_.size()));
    epoch_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  drain(0);
  // The other threads finish their last block within microseconds: spin (with the CPU's pause
  // hint) before giving the core away, a system call per check costs more than the wait.
  for (int spins = 0; busy_.load(std::memory_order_acquire) != 0; ++spins) {
    if (spins < 4096)
      cpu_relax();
    else
      std::this_thread::yield();
  }
  running_.store(false, std::memory_order_release);
  if (error_) {
    std::exception_ptr error = nullptr;
    std::swap(error, error_);
    std::rethrow_exception(error);
  }
}

void for_blocks_on_caller(std::size_t count, std::size_t block,
                          const std::function<void(std::size_t, std::size_t)>& fn) {
  if (block == 0) block = 1;
  std::exception_ptr first = nullptr;
  for (std::size_t b = 0; b < count; b += block) {
    try {
      fn(b, b + block < count ? b + block : count);
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace xf::jobs
