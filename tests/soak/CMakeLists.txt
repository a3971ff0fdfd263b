# The soak: 8 characters in repeated extremes for 5 simulated minutes (XF_SOAK_MINUTES=60 for the hour).
xf_add_test(xf_soak_tests SOURCES soak_test.cpp DEPS xf::extreme_face xf::assets TIMEOUT 900)
target_include_directories(xf_soak_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/facs)
# The sanitizer build runs a shorter soak (ASan and UBSan slow the tick several times) and leaves
# resident memory to LeakSanitizer (ASan's quarantine keeps freed memory resident).
if(XF_SANITIZE)
  target_compile_definitions(xf_soak_tests PRIVATE XF_SOAK_DEFAULT_MINUTES=2 XF_SOAK_CHECK_RSS=0)
else()
  target_compile_definitions(xf_soak_tests PRIVATE XF_SOAK_DEFAULT_MINUTES=5 XF_SOAK_CHECK_RSS=1)
endif()
