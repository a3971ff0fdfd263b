# ExtremeFace: extreme facial expressions (FACS, sweat/tears SPH, spectral blush) for ECS engines.
cmake_minimum_required(VERSION 3.25)
project(ExtremeFace VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Samples, tests and benchmarks only when we are the top-level project (add_subdirectory/FetchContent
# users get the libraries and nothing else unless they ask).
option(XF_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(XF_BUILD_SAMPLE_GAME "Build the sample game" ${PROJECT_IS_TOP_LEVEL})
option(XF_BUILD_BENCHMARKS "Build the Google Benchmark executables (not run by ctest)" ${PROJECT_IS_TOP_LEVEL})
option(XF_BUILD_TOOLS "Build the xf command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(XF_SANITIZE "Build every target with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(XF_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang only; instruments every target)" OFF)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/scripts/cmake")
include(XfTargets)
include(GNUInstallDirs)

if(XF_SANITIZE)
  # Applied to every target, ours and test frameworks' objects we compile, so reports are complete.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(XF_BUILD_FUZZERS)
  # libFuzzer needs clang. Every target gets coverage instrumentation and ASan + UBSan, so the
  # fuzzers see (and stop at) any memory error or undefined behaviour in the code they reach;
  # tests/fuzz links the fuzzer runtime. scripts/fuzz.sh configures such a build in build/fuzz.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "XF_BUILD_FUZZERS needs clang (libFuzzer); configure with CXX=clang++ CC=clang "
                        "(this is ${CMAKE_CXX_COMPILER_ID})")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(glm REQUIRED)
find_package(Threads REQUIRED)

# Plain-data components and the libraries (modules) come first; systems build on both.
add_subdirectory(components)
add_subdirectory(modules)
add_subdirectory(systems)
add_subdirectory(modules/plugin)

if(XF_BUILD_TOOLS)
  add_subdirectory(modules/cli)
endif()
if(XF_BUILD_SAMPLE_GAME)
  add_subdirectory(sample_game)
endif()
if(XF_BUILD_TESTS OR XF_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(XF_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

xf_install_package()
