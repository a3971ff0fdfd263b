# xf_bench_fluid_support — what only the dam-break benchmark (S1) and the SPH tests use: the
# neighbour-list solver (NeighbourListSolver, on the library's SphSolver stages), owning particle
# arrays, a lattice block and integration in a box (free_fluid.hpp). Its hot loops are compiled
# per instruction set as the library's are (xf_fluid_simd_copies) and reach the library's private
# 8-lane helpers (modules/fluid/src).
add_library(xf_bench_fluid_support STATIC neighbour_list_solver.cpp free_fluid.cpp)
xf_configure_target(xf_bench_fluid_support)
xf_fluid_simd_copies(xf_bench_fluid_support BASELINE bench_kernels_baseline.cpp AVX2 bench_kernels_avx2.cpp AVX512
                     bench_kernels_avx512.cpp)
# As xf_fluid: the solver's own sqrt without errno, after xf_configure_target's -fno-fast-math.
target_compile_options(xf_bench_fluid_support PRIVATE -fno-math-errno -Wno-psabi)
target_include_directories(xf_bench_fluid_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${PROJECT_SOURCE_DIR}/modules/fluid/src)
target_link_libraries(xf_bench_fluid_support PUBLIC xf::fluid)
target_compile_features(xf_bench_fluid_support PUBLIC cxx_std_20)
