# Installs ExtremeFace into a temporary prefix, then configures, builds and runs a tiny outside
# project against it with find_package(ExtremeFace) — what a game studio does.
add_test(NAME xf_package_install_test
  COMMAND ${CMAKE_COMMAND}
    -DXF_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DXF_CONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DXF_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
    -DXF_BUILD_TYPE=$<CONFIG>
    -DXF_SANITIZE=${XF_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_package_test.cmake)
set_tests_properties(xf_package_install_test PROPERTIES TIMEOUT 600 LABELS "package")

# add_subdirectory/FetchContent use: configure a game that vendors the source tree (configure
# only — building it would rebuild every library) and check that only the libraries come along.
add_test(NAME xf_subdirectory_consumer_test
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/subdirectory_consumer
          -B ${CMAKE_CURRENT_BINARY_DIR}/subdirectory_consumer -DXF_SOURCE_DIR=${PROJECT_SOURCE_DIR})
set_tests_properties(xf_subdirectory_consumer_test PROPERTIES TIMEOUT 300 LABELS "package"
  PASS_REGULAR_EXPRESSION "only ExtremeFace's libraries were added")
