# Skin benchmarks: table build, direct spectral evaluation, per-vertex colour of the ICT head.
set(XF_SKIN_BENCH_DEPS xf::skin xf::system_blush xf::components xf::ecs)
xf_add_benchmark(xf_skin_bench SOURCES skin_bench.cpp DEPS ${XF_SKIN_BENCH_DEPS})
if(TARGET xf::assets)
  target_link_libraries(xf_skin_bench PRIVATE xf::assets)
  target_compile_definitions(xf_skin_bench PRIVATE XF_HAVE_ASSET_LOADER=1)
endif()
