# Level of detail: components/detail.hpp honoured by the expression, fluid and blush stages.
xf_add_test(xf_lod_tests SOURCES detail_test.cpp DEPS xf::extreme_face xf::assets xf::beads)
target_include_directories(xf_lod_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/facs)
