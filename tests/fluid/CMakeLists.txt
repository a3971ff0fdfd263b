# The benchmark support target (the neighbour-list solver, free-fluid arrays), shared with the tests.
if(NOT TARGET xf_bench_fluid_support)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/fluid/support ${PROJECT_BINARY_DIR}/tests/bench/fluid/support)
endif()
# xf_fluid_tests — SPH kernels, neighbour grid, SPH step, and (when the fluid systems and the asset
# loader are built) the emit / sph_step / surface_constraint stages on the real ICT head.
set(XF_FLUID_TEST_SOURCES test_kernels.cpp test_sph.cpp)
set(XF_FLUID_TEST_DEPS xf_bench_fluid_support xf::fluid xf::math)
if(TARGET xf::system_fluid AND TARGET xf::assets)
  list(APPEND XF_FLUID_TEST_SOURCES ${PROJECT_SOURCE_DIR}/tests/surface/face_fixture.cpp test_face_fixture.cpp
       test_fluid_systems.cpp test_face_collision.cpp)
  list(APPEND XF_FLUID_TEST_DEPS xf::system_fluid xf::assets xf::ecs)
endif()
xf_add_test(xf_fluid_tests SOURCES ${XF_FLUID_TEST_SOURCES} DEPS ${XF_FLUID_TEST_DEPS})
target_include_directories(xf_fluid_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/surface)
