# xf::surface — drops on a moving face, without the ECS: the mesh geometry and walk, the morph-aware
# collider, the on-skin SPH step and surface constraint, grouping drops by face, sampling skin points.
# xf::surface_state is its header-only drop state (components/particle.hpp uses it).
xf_add_library(surface_state)
xf_add_library(surface SOURCES src/geometry.cpp src/collider.cpp src/drops.cpp src/sampling.cpp
  DEPS xf::surface_state xf::assets xf::fluid xf::jobs xf::math glm::glm)
