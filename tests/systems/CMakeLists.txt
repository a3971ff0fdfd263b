# xf_systems_tests — the stages as a game runs them, one folder per system (mirroring systems/):
# the expression stage, the emit / sph_step / surface_constraint stages and the blush stage, on the
# real ICT head and synthetic faces. (The render stage's tests need a display: tests/systems/render,
# built into xf_render_tests.)
if(NOT TARGET xf_bench_fluid_support)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/fluid/support ${PROJECT_BINARY_DIR}/tests/bench/fluid/support)
endif()
xf_add_test(xf_systems_tests
  SOURCES expression/expression_system_test.cpp fluid/fluid_systems_test.cpp fluid/face_collision_test.cpp
          fluid/fluid_scene.cpp ${PROJECT_SOURCE_DIR}/tests/surface/face_fixture.cpp blush/blush_system_test.cpp
  DEPS xf::system_expression xf::system_fluid xf::system_blush xf::facs xf::fluid xf::assets xf::ecs
       xf_bench_fluid_support)
target_compile_definitions(xf_systems_tests PRIVATE XF_HAVE_ASSET_LOADER=1)
target_include_directories(xf_systems_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/surface ${PROJECT_SOURCE_DIR}/tests/facs
                                                    ${PROJECT_SOURCE_DIR}/tests/skin
                                                    ${CMAKE_CURRENT_SOURCE_DIR}/fluid)
