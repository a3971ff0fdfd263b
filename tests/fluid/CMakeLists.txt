# xf_fluid_tests — SPH kernels, neighbour grid, SPH step (and the fluid systems on a face when the
# fluid systems are built).
set(XF_FLUID_TEST_SOURCES test_kernels.cpp test_sph.cpp)
set(XF_FLUID_TEST_DEPS xf::fluid xf::math)
if(TARGET xf::system_fluid)
  list(APPEND XF_FLUID_TEST_SOURCES test_fluid_systems.cpp test_face_fixture.cpp)
  list(APPEND XF_FLUID_TEST_DEPS xf::system_fluid)
  if(TARGET xf::assets)
    list(APPEND XF_FLUID_TEST_SOURCES test_fluid_ict.cpp)
    list(APPEND XF_FLUID_TEST_DEPS xf::assets)
  endif()
endif()
xf_add_test(xf_fluid_tests SOURCES ${XF_FLUID_TEST_SOURCES} DEPS ${XF_FLUID_TEST_DEPS})
