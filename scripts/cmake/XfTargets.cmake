# Shared target conventions for ExtremeFace: every module, system and tool goes through these so the
# warning set, the floating-point rules and the install/export set are decided in one place.

set(XF_WARNINGS -Wall -Wextra -Wpedantic -Wconversion -Wshadow)

# Determinism: no contraction of a*b+c into FMA (results would depend on the instruction set chosen
# by the compiler), never -ffast-math. Applied to all our code, which is all simulation-relevant.
set(XF_FP_FLAGS -ffp-contract=off -fno-fast-math)

set_property(GLOBAL PROPERTY XF_EXPORTED_TARGETS "")

# xf_configure_target(target) — warnings and FP flags on one of our own targets.
function(xf_configure_target target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_options(${target} PRIVATE ${XF_WARNINGS} ${XF_FP_FLAGS})
endfunction()

# xf_add_library(name SOURCES ... [DEPS ...] [PRIVATE_DEPS ...] [INCLUDE_ROOT dir])
# Creates target xf_<name> with alias xf::<name>. Headers live in <dir>/include (modules) or are
# reached from INCLUDE_ROOT (components, systems: `#include <systems/blush/blush_system.hpp>`).
function(xf_add_library name)
  cmake_parse_arguments(ARG "" "INCLUDE_ROOT" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target xf_${name})
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    set(scope PUBLIC)
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(xf::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME xf_${name})
  if(ARG_INCLUDE_ROOT)
    target_include_directories(${target} ${scope}
      $<BUILD_INTERFACE:${ARG_INCLUDE_ROOT}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/extreme_face>)
  else()
    target_include_directories(${target} ${scope}
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  target_compile_features(${target} ${scope} cxx_std_20)
  if(ARG_DEPS)
    target_link_libraries(${target} ${scope} ${ARG_DEPS})
  endif()
  if(ARG_PRIVATE_DEPS)
    target_link_libraries(${target} PRIVATE ${ARG_PRIVATE_DEPS})
  endif()
  xf_configure_target(${target})
  install(TARGETS ${target} EXPORT ExtremeFaceTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# xf_add_system(name SOURCES ... DEPS ...) — a system folder under systems/<name>/.
function(xf_add_system name)
  xf_add_library(system_${name} INCLUDE_ROOT ${PROJECT_SOURCE_DIR} ${ARGN})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/extreme_face/systems/${name}
    FILES_MATCHING PATTERN "*.hpp")
endfunction()

# xf_add_test(name SOURCES ... DEPS ... [LABELS ...] [XVFB]) — one GoogleTest executable per area.
function(xf_add_test name)
  cmake_parse_arguments(ARG "XVFB" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    XF_TEST_ASSETS_DIR="${PROJECT_SOURCE_DIR}/tests/data/assets"
    XF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    XF_BINARY_DIR="${PROJECT_BINARY_DIR}")
  xf_configure_target(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(ARG_XVFB)
    # Render tests need a display: run under xvfb-run with Mesa's software rasteriser.
    add_test(NAME ${name} COMMAND xvfb-run -a -s "-screen 0 1920x1080x24" $<TARGET_FILE:${name}>)
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
  if(ARG_XVFB)
    xf_gl_test_environment(${name})
  endif()
endfunction()

# GL processes under the sanitizers: Mesa's driver is dlopen()ed and its few bytes of start-up
# allocations are reported as leaks from an "<unknown module>" once it is unloaded, which no
# suppression can match. For tests that open a GL context, leak detection is off; every other
# AddressSanitizer and UBSan check stays on (and leaks are still checked in all other tests).
function(xf_gl_test_environment test)
  if(XF_SANITIZE)
    set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endfunction()

# xf_add_benchmark(name SOURCES ... DEPS ...) — Google Benchmark executable, built, not run by ctest.
function(xf_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    XF_TEST_ASSETS_DIR="${PROJECT_SOURCE_DIR}/tests/data/assets")
  xf_configure_target(${name})
endfunction()

# Package config so a game can find_package(ExtremeFace) and link xf::extreme_face.
function(xf_install_package)
  include(CMakePackageConfigHelpers)
  install(EXPORT ExtremeFaceTargets NAMESPACE xf:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ExtremeFace)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/scripts/cmake/ExtremeFaceConfig.cmake.in
    ${PROJECT_BINARY_DIR}/ExtremeFaceConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ExtremeFace)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/ExtremeFaceConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/ExtremeFaceConfig.cmake ${PROJECT_BINARY_DIR}/ExtremeFaceConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ExtremeFace)
endfunction()
