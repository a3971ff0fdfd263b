xf_add_test(xf_determinism_tests SOURCES ecs_reference_scene_test.cpp DEPS xf::ecs)
