xf_add_test(xf_facs_tests
  SOURCES catalogue_test.cpp presets_rules_test.cpp envelope_test.cpp rig_test.cpp deform_test.cpp
          ict_head_test.cpp system_test.cpp
  DEPS xf::facs xf::system_expression xf::assets xf::ecs)
