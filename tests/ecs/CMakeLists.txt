xf_add_test(xf_ecs_tests
  SOURCES entity_test.cpp storage_view_test.cpp command_buffer_test.cpp schedule_test.cpp clock_test.cpp
          reflect_snapshot_test.cpp rng_hash_test.cpp workers_test.cpp
  DEPS xf::ecs)
