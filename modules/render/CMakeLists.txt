# xf::render — the OpenGL 3.3 core renderer: GLFW window/context (visible or invisible under Xvfb),
# libepoxy for GL entry points, face/eye/teeth/lash/tear-film materials, droplet impostors, texture
# sweat, camera presets, three-point lights, MSAA, gamma-correct output, PNG readback (stb).
find_package(PkgConfig REQUIRED)
pkg_check_modules(XF_EPOXY REQUIRED IMPORTED_TARGET epoxy)
# GLFW through its CMake package (target glfw) and epoxy as PkgConfig::XF_EPOXY: the names the
# installed ExtremeFaceConfig.cmake recreates for a game that find_package()s us.
find_package(glfw3 REQUIRED)
pkg_check_modules(XF_STB REQUIRED stb)
# Dear ImGui (Debian's libimgui-dev ships the core and the GLFW/OpenGL3 backends in one static
# library): the live tuning panel of `xf view` and of games that want one.
pkg_check_modules(XF_IMGUI REQUIRED imgui)

xf_add_library(render
  SOURCES src/context.cpp src/renderer.cpp src/face_paint.cpp src/skin_detail.cpp src/shaders.cpp src/gl_util.cpp src/image.cpp src/camera.cpp
          src/face_frame.cpp src/sweat_texture.cpp src/materials.cpp src/lights.cpp src/imgui_layer.cpp src/props.cpp
  DEPS xf::components xf::math glm::glm glfw PkgConfig::XF_EPOXY)
# ImGui by absolute library path and include directory (system paths), so the exported target
# needs no pkg-config target of its own in the consumer.
target_link_libraries(xf_render PUBLIC ${XF_IMGUI_LINK_LIBRARIES})
target_include_directories(xf_render SYSTEM PUBLIC ${XF_IMGUI_INCLUDE_DIRS})
# stb is header-only for us: image.cpp compiles stb_image(_write) with *_STATIC, so its symbols never
# clash with the copy xf::assets compiles for tinygltf.
target_include_directories(xf_render PRIVATE ${XF_STB_INCLUDE_DIRS})
# FaceMesh (xf/assets/face_mesh.hpp) is the input; link xf::assets when it exists, else its headers.
if(TARGET xf::assets)
  target_link_libraries(xf_render PUBLIC xf::assets)
else()
  target_include_directories(xf_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/modules/assets/include>)
endif()
