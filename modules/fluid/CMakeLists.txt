# xf::fluid — SPH core: Müller 2003 kernels, counting-sorted uniform neighbour grid, the SPH step on
# float structure-of-arrays, and a small deterministic parallel-for. No ECS dependency: the fluid
# systems (systems/fluid) gather particles into these arrays.
xf_add_library(fluid
  SOURCES src/neighbour_grid.cpp src/sph.cpp src/parallel.cpp
  DEPS Threads::Threads)
# sqrt without errno lets the per-lane square roots vectorise; the results are unchanged (IEEE
# correctly rounded either way) — this is not -ffast-math.
target_compile_options(xf_fluid PRIVATE -fno-math-errno)
# The 8-float vector helpers are inlined inside one file; the ABI note about passing them is moot.
set_source_files_properties(src/sph.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
