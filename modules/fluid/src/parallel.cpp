#include "xf/fluid/parallel.hpp"

namespace xf::fluid {

WorkerPool::WorkerPool(unsigned threads) {
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this] { worker_loop(); });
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

void WorkerPool::drain() {
  for (;;) {
    const std::size_t b = next_block_.fetch_add(1);
    if (b >= blocks_) return;
    const std::size_t begin = b * block_;
    const std::size_t end = begin + block_ < count_ ? begin + block_ : count_;
    (*job_)(begin, end);
  }
}

void WorkerPool::worker_loop() {
  std::uint64_t seen = 0;
  for (;;) {
    // Spin a little first: the SPH step issues its passes back to back.
    int spins = 0;
    while (epoch_.load(std::memory_order_acquire) == seen && spins < 20000) {
      ++spins;
      std::this_thread::yield();
    }
    if (epoch_.load(std::memory_order_acquire) == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return epoch_.load() != seen; });
    }
    seen = epoch_.load(std::memory_order_acquire);
    if (stop_.load()) return;
    drain();
    busy_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

void WorkerPool::for_blocks(std::size_t count, std::size_t block,
                            const std::function<void(std::size_t, std::size_t)>& fn) {
  if (count == 0) return;
  if (block == 0) block = 1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    count_ = count;
    block_ = block;
    blocks_ = (count + block - 1) / block;
    next_block_.store(0);
    busy_.store(static_cast<unsigned>(workers_.size()));
    epoch_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  drain();
  while (busy_.load(std::memory_order_acquire) != 0) std::this_thread::yield();
}

}  // namespace xf::fluid
