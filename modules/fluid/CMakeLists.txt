# xf::fluid — SPH core: Müller 2003 kernels, counting-sorted uniform neighbour grid, the SPH step on
# float structure-of-arrays, on the engine's worker threads (xf::jobs). No ECS dependency: the
# fluid systems (systems/fluid) gather particles into these arrays.
set(xf_fluid_sources src/neighbour_grid.cpp src/sph.cpp src/simd_kernels_baseline.cpp)
# The hot loops again with AVX2 and with AVX-512 (picked at run time; same bits as the baseline copy).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND xf_fluid_sources src/simd_kernels_avx2.cpp src/simd_kernels_avx512.cpp)
  set_source_files_properties(src/simd_kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
  # No -mno-fma here: Clang treats AVX-512 as implying FMA and would turn it off. -ffp-contract=off
  # (every simulation file has it) is what keeps a * b + c two roundings, in every copy.
  set_source_files_properties(src/simd_kernels_avx512.cpp PROPERTIES
                              COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx512dq;-mavx512bw;-mpopcnt")
  set(xf_fluid_avx2 ON)
endif()
xf_add_library(fluid SOURCES ${xf_fluid_sources} DEPS xf::jobs)
if(xf_fluid_avx2)
  target_compile_definitions(xf_fluid PRIVATE XF_FLUID_HAVE_AVX2)
endif()
# sqrt without errno lets the per-lane square roots vectorise; the results are unchanged (IEEE
# correctly rounded either way) — this is not -ffast-math. The 8-float vector helpers never cross a
# function boundary by value, so the ABI note about passing them is moot.
target_compile_options(xf_fluid PRIVATE -fno-math-errno -Wno-psabi)
