# xf::fluid — SPH core: Müller 2003 kernels, counting-sorted uniform neighbour grid, the SPH step on
# float structure-of-arrays, and a small deterministic parallel-for. No ECS dependency: the fluid
# systems (systems/fluid) gather particles into these arrays.
xf_add_library(fluid
  SOURCES src/neighbour_grid.cpp src/sph.cpp src/parallel.cpp
  DEPS Threads::Threads)
