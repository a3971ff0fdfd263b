xf_add_test(xf_facs_tests
  SOURCES catalogue_test.cpp presets_rules_test.cpp envelope_test.cpp rig_test.cpp deform_test.cpp
          ict_head_test.cpp
  DEPS xf::facs xf::system_expression xf::assets xf::ecs)

# The `xf pose` tool end to end (when the tool is built): JSON out, errors as JSON, a posed GLB that
# loads back.
if(TARGET xf)
  set(ict ${PROJECT_SOURCE_DIR}/tests/data/assets/ict-facekit/ICTFaceModel_57targets_sparse.glb)
  add_test(NAME xf_pose_fear COMMAND xf pose ${ict} --expression fear --family seed --au 12R:0.5 --time 0.5
           --out ${CMAKE_CURRENT_BINARY_DIR}/posed_fear.glb)
  set_tests_properties(xf_pose_fear PROPERTIES
    PASS_REGULAR_EXPRESSION "\"code\": \"AU1\".*\"browInnerUp_L\": 1\\.0.*\"unmapped_aus\".*\"brow_left\".*\"max_displacement_mm\""
    FIXTURES_SETUP xf_pose_glb)
  add_test(NAME xf_pose_reload COMMAND xf pose ${CMAKE_CURRENT_BINARY_DIR}/posed_fear.glb --expression fear)
  set_tests_properties(xf_pose_reload PROPERTIES PASS_REGULAR_EXPRESSION "\"mesh\": \"ICTFaceModel\"" FIXTURES_REQUIRED xf_pose_glb)
  add_test(NAME xf_pose_bad_expression COMMAND xf pose ${ict} --expression glee)
  set_tests_properties(xf_pose_bad_expression PROPERTIES PASS_REGULAR_EXPRESSION "\"code\": \"unknown_expression\"")
endif()
