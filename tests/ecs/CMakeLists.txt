xf_add_test(xf_ecs_tests SOURCES entity_test.cpp DEPS xf::ecs)
