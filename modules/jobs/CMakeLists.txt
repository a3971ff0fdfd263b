# xf::jobs — the engine's worker threads: a deterministic parallel-for (fixed blocks, results
# bit-identical for any thread count) that the systems of a world share (xf/ecs/workers.hpp).
xf_add_library(jobs SOURCES src/worker_pool.cpp DEPS Threads::Threads)
