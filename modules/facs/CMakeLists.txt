# xf::facs — FACS action-unit catalogue, expression presets (data/presets.json), combination rules
# and blink parameters (data/rules.json), AU -> morph-target mapping (data/arkit_map.json, per-asset
# overrides), envelopes and mesh deformation. The JSON documents are compiled into the library so an
# installed build needs no data files; they are also installed for games to copy and edit.
find_package(nlohmann_json 3 REQUIRED)

set(xf_facs_data presets rules arkit_map)
foreach(doc ${xf_facs_data})
  string(TOUPPER ${doc} DOC)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/${doc}.json XF_FACS_${DOC}_JSON)
  if(XF_FACS_${DOC}_JSON MATCHES "\\)xf_json\"")
    message(FATAL_ERROR "modules/facs/data/${doc}.json contains the raw-string delimiter )xf_json\"")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/${doc}.json)
endforeach()
configure_file(src/builtin_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_data.cpp @ONLY)

# The face-mesh contract header lives in modules/assets; link xf::assets when that target exists
# (it always does in a full tree), otherwise just its headers (FaceMesh is plain data).
if(TARGET xf::assets)
  set(xf_facs_assets xf::assets)
else()
  set(xf_facs_assets "")
endif()

xf_add_library(facs
  SOURCES src/catalogue.cpp src/envelope.cpp src/presets.cpp src/rules.cpp src/rig.cpp src/deform.cpp
          src/expression.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_data.cpp
  DEPS xf::components xf::math glm::glm ${xf_facs_assets}
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
target_include_directories(xf_facs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
if(NOT TARGET xf::assets)
  target_include_directories(xf_facs PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/modules/assets/include>)
endif()
install(FILES data/presets.json data/rules.json data/arkit_map.json DESTINATION ${CMAKE_INSTALL_DATADIR}/extreme_face/facs)
