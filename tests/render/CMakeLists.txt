# Render tests: need a display, so ctest runs them under xvfb-run (Mesa llvmpipe).
xf_add_test(xf_render_tests
  SOURCES render_test.cpp image_test.cpp sweat_test.cpp cli_test.cpp skin_detail_test.cpp procedural_face.cpp
          render_helpers.cpp
          ${PROJECT_SOURCE_DIR}/tests/systems/render/render_system_test.cpp
  DEPS xf::render xf::system_render
  LABELS render
  XVFB)
target_include_directories(xf_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET xf::assets)
  target_compile_definitions(xf_render_tests PRIVATE XF_RENDER_HAVE_ASSETS=1)
endif()
if(TARGET xf::system_blush)
  target_link_libraries(xf_render_tests PRIVATE xf::system_blush)
  target_compile_definitions(xf_render_tests PRIVATE XF_RENDER_HAVE_BLUSH=1)
endif()
target_compile_definitions(xf_render_tests PRIVATE XF_RENDER_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/data/render")
# The `xf render` end-to-end tests run the tool when this tree builds it.
if(TARGET xf)
  add_dependencies(xf_render_tests xf)
  target_compile_definitions(xf_render_tests PRIVATE XF_RENDER_CLI_PATH="$<TARGET_FILE:xf>")
endif()
# The face as a player sees it: the ICT head through every stage, measured with the ids image.
if(TARGET xf::extreme_face)
  xf_add_test(xf_face_look_tests
    SOURCES face_look_test.cpp procedural_face.cpp render_helpers.cpp
    DEPS xf::extreme_face xf::render xf::system_render xf::assets
    LABELS render
    XVFB)
  target_compile_definitions(xf_face_look_tests PRIVATE XF_RENDER_HAVE_ASSETS=1)
endif()
