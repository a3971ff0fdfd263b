xf_add_test(xf_beads_tests SOURCES bead_field_test.cpp DEPS xf::beads)
