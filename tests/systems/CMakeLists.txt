# xf_systems_tests — the stages as a game runs them, one folder per system (mirroring systems/):
# the expression stage, and the emit / sph_step / surface_constraint stages on the real ICT head.
# (The blush stage is tested with the skin model in tests/skin, the render stage in tests/render.)
if(NOT TARGET xf_bench_fluid_support)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/fluid/support ${PROJECT_BINARY_DIR}/tests/bench/fluid/support)
endif()
xf_add_test(xf_systems_tests
  SOURCES expression/expression_system_test.cpp fluid/fluid_systems_test.cpp fluid/face_collision_test.cpp
          fluid/fluid_scene.cpp ${PROJECT_SOURCE_DIR}/tests/surface/face_fixture.cpp
  DEPS xf::system_expression xf::system_fluid xf::facs xf::fluid xf::assets xf::ecs xf_bench_fluid_support)
target_include_directories(xf_systems_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/surface ${PROJECT_SOURCE_DIR}/tests/facs
                                                    ${CMAKE_CURRENT_SOURCE_DIR}/fluid)
