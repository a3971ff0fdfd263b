xf_add_test(xf_eyes_tests SOURCES eye_dynamics_test.cpp DEPS xf::system_eyes)
