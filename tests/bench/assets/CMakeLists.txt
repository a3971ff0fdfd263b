xf_add_benchmark(xf_assets_bench SOURCES assets_bench.cpp DEPS xf::assets)
