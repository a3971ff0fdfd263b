# xf_assets_tests: loader, regions, hostile files. A Draco-compressed ICT head is made at build time
# with the project's own xf_draco_pack (sequential encoding keeps the vertex order, so the
# uncompressed morph targets still line up; Debian's draco_transcoder refuses morph targets).
set(XF_ICT_GLB ${PROJECT_SOURCE_DIR}/tests/data/assets/ict-facekit/ICTFaceModel_57targets_sparse.glb)
set(XF_ICT_DRACO ${CMAKE_CURRENT_BINARY_DIR}/generated/ICTFaceModel_draco.glb)
add_custom_command(OUTPUT ${XF_ICT_DRACO}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND xf_draco_pack ${XF_ICT_GLB} ${XF_ICT_DRACO} --qp 16 --qn 12 --qt 14
  DEPENDS xf_draco_pack ${XF_ICT_GLB}
  COMMENT "Draco-compressing the ICT head for the assets tests")
add_custom_target(xf_assets_ict_draco DEPENDS ${XF_ICT_DRACO})

xf_add_test(xf_assets_tests
  SOURCES loader_test.cpp regions_test.cpp files_test.cpp hostile_test.cpp features_test.cpp inspect_test.cpp memory_test.cpp
          heads_test.cpp
  DEPS xf::assets)
add_dependencies(xf_assets_tests xf_assets_ict_draco)
target_compile_definitions(xf_assets_tests PRIVATE XF_ICT_DRACO="${XF_ICT_DRACO}")
