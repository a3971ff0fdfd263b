# Render benchmarks: frame time at 1280×720 (needs a display: run under xvfb-run, see README.md).
xf_add_benchmark(xf_render_bench SOURCES render_bench.cpp DEPS xf::render xf::assets)
