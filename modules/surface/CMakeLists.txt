# xf::surface — drops on a moving face, without the ECS: the mesh geometry and walk, the morph-aware
# collider, the on-skin SPH step and surface constraint, grouping drops by face, sampling skin points.
# xf::surface_state is its header-only drop state (components/particle.hpp uses it).
xf_add_library(surface_state)
xf_add_library(surface SOURCES src/geometry.cpp src/collider.cpp src/drops.cpp src/sampling.cpp
  DEPS xf::surface_state xf::assets xf::fluid xf::jobs xf::math glm::glm)
# The collider's leaf test, compiled per instruction set as the SPH loops are (modules/fluid).
xf_fluid_simd_copies(xf_surface BASELINE src/leaf_test_baseline.cpp AVX2 src/leaf_test_avx2.cpp AVX512
                     src/leaf_test_avx512.cpp)
