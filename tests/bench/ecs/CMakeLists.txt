xf_add_benchmark(xf_bench_ecs SOURCES ecs_bench.cpp DEPS xf::ecs)
