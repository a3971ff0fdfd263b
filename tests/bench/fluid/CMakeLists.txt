# Fluid benchmarks (not run by ctest): S1 dam break, S2 face scene (when the fluid systems exist).
# The benchmark support target (the neighbour-list solver, free-fluid arrays), shared with the tests.
if(NOT TARGET xf_bench_fluid_support)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/fluid/support ${PROJECT_BINARY_DIR}/tests/bench/fluid/support)
endif()
xf_add_benchmark(xf_bench_fluid_s1 SOURCES bench_s1_dam_break.cpp DEPS xf_bench_fluid_support)
if(TARGET xf::system_fluid AND TARGET xf::assets AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_s2_face_scene.cpp)
  xf_add_benchmark(xf_bench_fluid_s2 SOURCES bench_s2_face_scene.cpp DEPS xf::system_fluid xf_bench_fluid_support)
  target_include_directories(xf_bench_fluid_s2 PRIVATE ${PROJECT_SOURCE_DIR}/tests/systems/fluid ${PROJECT_SOURCE_DIR}/tests/surface)
  target_sources(xf_bench_fluid_s2 PRIVATE ${PROJECT_SOURCE_DIR}/tests/systems/fluid/fluid_scene.cpp
                 ${PROJECT_SOURCE_DIR}/tests/surface/face_fixture.cpp)
  if(TARGET xf::assets)
    target_link_libraries(xf_bench_fluid_s2 PRIVATE xf::assets)
    target_compile_definitions(xf_bench_fluid_s2 PRIVATE XF_HAVE_ASSETS=1)
  endif()
endif()
# S3: 8 plugin characters in full fear and sadness (the bead field, tears), the fluid stages timed.
if(TARGET xf::extreme_face AND TARGET xf::assets)
  xf_add_benchmark(xf_bench_fluid_s3 SOURCES bench_s3_emotional_faces.cpp DEPS xf::extreme_face xf::assets)
endif()
