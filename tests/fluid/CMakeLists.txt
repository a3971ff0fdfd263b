# xf_fluid_tests — SPH kernels, neighbour grid, SPH step, and (when the fluid systems and the asset
# loader are built) the emit / sph_step / surface_constraint stages on the real ICT head.
set(XF_FLUID_TEST_SOURCES test_kernels.cpp test_sph.cpp)
set(XF_FLUID_TEST_DEPS xf::fluid xf::math)
if(TARGET xf::system_fluid AND TARGET xf::assets)
  list(APPEND XF_FLUID_TEST_SOURCES ${PROJECT_SOURCE_DIR}/tests/surface/face_fixture.cpp test_face_fixture.cpp
       test_fluid_systems.cpp test_face_collision.cpp)
  list(APPEND XF_FLUID_TEST_DEPS xf::system_fluid xf::assets xf::ecs)
endif()
xf_add_test(xf_fluid_tests SOURCES ${XF_FLUID_TEST_SOURCES} DEPS ${XF_FLUID_TEST_DEPS})
target_include_directories(xf_fluid_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/surface)
