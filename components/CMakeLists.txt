# xf::components — plain-data components, one header per component: `#include <components/face.hpp>`.
xf_add_library(components INCLUDE_ROOT ${PROJECT_SOURCE_DIR} DEPS glm::glm xf::ecs xf::surface_state xf::assets)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/extreme_face/components
  FILES_MATCHING PATTERN "*.hpp")
