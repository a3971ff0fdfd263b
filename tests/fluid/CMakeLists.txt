# The benchmark support target (the neighbour-list solver, free-fluid arrays), shared with the tests.
if(NOT TARGET xf_bench_fluid_support)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/fluid/support ${PROJECT_BINARY_DIR}/tests/bench/fluid/support)
endif()
# xf_fluid_tests — SPH kernels, neighbour grid, SPH step (xf::fluid, no ECS). The fluid stages on
# the ICT head are tested in tests/systems/fluid.
xf_add_test(xf_fluid_tests SOURCES kernels_test.cpp sph_test.cpp DEPS xf_bench_fluid_support xf::fluid xf::math)
