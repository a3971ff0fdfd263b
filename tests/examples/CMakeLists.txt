# The README's worked examples ("Add your own component and system", "Read the body back into
# play"), compiled and run as tests.
xf_add_test(xf_examples_tests SOURCES add_component_and_system_test.cpp read_the_body_test.cpp
  DEPS xf::extreme_face xf::components xf::assets)
