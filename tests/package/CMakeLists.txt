# Installs ExtremeFace into a temporary prefix, then configures, builds and runs a tiny outside
# project against it with find_package(ExtremeFace) — what a game studio does.
add_test(NAME xf_package_install_test
  COMMAND ${CMAKE_COMMAND}
    -DXF_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DXF_CONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DXF_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
    -DXF_BUILD_TYPE=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_package_test.cmake)
set_tests_properties(xf_package_install_test PROPERTIES TIMEOUT 600 LABELS "package")
