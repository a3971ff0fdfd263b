# The sample game played headless end to end: what players would see, checked through the world.
if(TARGET xf_sample_game)
  xf_add_test(xf_integration_tests SOURCES game_session_test.cpp DEPS xf_sample_game TIMEOUT 600)
endif()

# The windowed game opens, plays 20 frames under Xvfb, and writes its last frame.
if(TARGET extreme_face_game)
  add_test(NAME xf_game_window_test
    COMMAND xvfb-run -a -s "-screen 0 1280x720x24" $<TARGET_FILE:extreme_face_game> --size 640x360 --frames 20
            --screenshot ${CMAKE_CURRENT_BINARY_DIR}/game_window.png)
  set_tests_properties(xf_game_window_test PROPERTIES TIMEOUT 300 LABELS "render"
    PASS_REGULAR_EXPRESSION "\"state_hash\"")
  xf_gl_test_environment(xf_game_window_test)
endif()
