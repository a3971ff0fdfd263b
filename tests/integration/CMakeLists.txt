# The sample game played headless end to end: what players would see, checked through the world.
if(TARGET xf_sample_game)
  xf_add_test(xf_integration_tests SOURCES game_session_test.cpp DEPS xf_sample_game TIMEOUT 600)
endif()
