# xf_jobs_tests — the engine's worker pool (xf::jobs).
xf_add_test(xf_jobs_tests SOURCES worker_pool_test.cpp DEPS xf::jobs)
