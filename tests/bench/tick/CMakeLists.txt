# The whole fixed tick of a crowd (every stage, no render), 1 to 64 characters.
if(TARGET xf::extreme_face AND TARGET xf::assets)
  xf_add_benchmark(xf_bench_whole_tick SOURCES bench_whole_tick.cpp DEPS xf::extreme_face xf::assets)
endif()
