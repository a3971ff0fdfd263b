xf_add_benchmark(xf_facs_bench SOURCES facs_bench.cpp DEPS xf::facs xf::system_expression xf::assets xf::ecs)
