# The README's worked example "Add your own component and system", compiled and run as a test.
xf_add_test(xf_examples_tests SOURCES add_component_and_system_test.cpp DEPS xf::extreme_face xf::components)
