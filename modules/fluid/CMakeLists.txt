# xf::fluid — SPH core: Müller 2003 kernels, counting-sorted uniform neighbour grid, the SPH step on
# float structure-of-arrays, on the engine's worker threads (xf::jobs). No ECS dependency: the
# fluid systems (systems/fluid) gather particles into these arrays.

# xf_fluid_simd_copies(target BASELINE file AVX2 file AVX512 file): hot loops compiled once per
# instruction set from one source, the copy that runs picked at run time through xf::fluid's
# simd_level_for() (src/simd_kernels.hpp: detail::pick). The one way this project builds code for
# several CPUs (the SPH loops, the benchmarks' neighbour-list loops, the collider's leaf test);
# every copy gets the same bits (-ffp-contract=off, no -ffast-math).
function(xf_fluid_simd_copies target)
  cmake_parse_arguments(ARG "" "BASELINE;AVX2;AVX512" "" ${ARGN})
  # sqrt without errno lets the per-lane square roots vectorise; the results are unchanged (IEEE
  # correctly rounded either way): this is not -ffast-math. (Per file, so after the target's
  # -fno-fast-math, which turns errno back on.) The 8-float vector helpers never cross a function
  # boundary by value, so the ABI note about passing them is moot.
  set(common "-fno-math-errno;-Wno-psabi")
  target_sources(${target} PRIVATE ${ARG_BASELINE})
  set_source_files_properties(${ARG_BASELINE} PROPERTIES COMPILE_OPTIONS "${common}")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    target_sources(${target} PRIVATE ${ARG_AVX2} ${ARG_AVX512})
    set_source_files_properties(${ARG_AVX2} PROPERTIES COMPILE_OPTIONS "${common};-mavx2;-mno-fma")
    # No -mno-fma here: Clang treats AVX-512 as implying FMA and would turn it off. -ffp-contract=off
    # (every simulation file has it) is what keeps a * b + c two roundings, in every copy.
    set_source_files_properties(${ARG_AVX512} PROPERTIES COMPILE_OPTIONS
                                "${common};-mavx512f;-mavx512vl;-mavx512dq;-mavx512bw;-mpopcnt")
    target_compile_definitions(${target} PRIVATE XF_FLUID_HAVE_AVX2)
  endif()
endfunction()

xf_add_library(fluid SOURCES src/neighbour_grid.cpp src/sph.cpp DEPS xf::jobs)
xf_fluid_simd_copies(xf_fluid BASELINE src/simd_kernels_baseline.cpp AVX2 src/simd_kernels_avx2.cpp AVX512
                     src/simd_kernels_avx512.cpp)
# The solver's own sqrt (the acceleration cap) without errno too (after xf_add_library's flags).
target_compile_options(xf_fluid PRIVATE -fno-math-errno -Wno-psabi)
