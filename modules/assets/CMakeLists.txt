# xf::assets — glTF 2.0 / GLB face assets into FaceMesh (see include/xf/assets/loader.hpp).
# tinygltf is compiled once, in src/tinygltf_impl.cpp, with Draco enabled; Debian's prebuilt
# libtinygltf is built without Draco, so it is deliberately not linked.
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XF_STB REQUIRED stb)

xf_add_library(assets
  SOURCES
    src/face_mesh.cpp
    src/document.cpp
    src/accessor.cpp
    src/loader.cpp
    src/topology.cpp
    src/regions.cpp
    src/rig.cpp
    src/tinygltf_impl.cpp
  DEPS glm::glm xf::math
  PRIVATE_DEPS draco::draco meshoptimizer::meshoptimizer)
# nlohmann_json is header-only in /usr/include; not linked as a target so the exported package
# needs no find_dependency for it.
# stb is header-only here (its implementation is compiled with tinygltf's).
target_include_directories(xf_assets PRIVATE ${XF_STB_INCLUDE_DIRS})
target_include_directories(xf_assets PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)


# Small project tool: Draco-compresses a GLB's primitives with sequential encoding (vertex order
# kept, so uncompressed morph targets still line up). Debian's draco_transcoder refuses morph
# targets. The tests use it to make a Draco ICT head at build time.
add_executable(xf_draco_pack tools/draco_pack.cpp)
target_link_libraries(xf_draco_pack PRIVATE draco::draco)
xf_configure_target(xf_draco_pack)
