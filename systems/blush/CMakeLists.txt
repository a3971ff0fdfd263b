# xf::system_blush — the blush stage: emotion → per-region blood (blush_dynamics) → per-vertex
# skin colour through the spectral table (xf::skin).
set(XF_BLUSH_DEPS xf::ecs xf::components xf::skin glm::glm)
if(TARGET xf::assets)
  list(APPEND XF_BLUSH_DEPS xf::assets)
endif()
xf_add_system(blush SOURCES blush_dynamics.cpp blush_system.cpp DEPS ${XF_BLUSH_DEPS})
if(NOT TARGET xf::assets)
  # Only the FaceMesh data contract (a header) is used; build against it until xf::assets exists.
  target_include_directories(xf_system_blush PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/modules/assets/include>)
endif()
