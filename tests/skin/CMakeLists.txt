# Skin colour from blood: data, colour pipeline, model physics, presets, table, blush dynamics and system.
set(XF_SKIN_TEST_DEPS xf::skin xf::system_blush xf::components xf::ecs)
set(XF_SKIN_TEST_DEFS "")
if(TARGET xf::assets)
  # With the asset loader the system tests also run on the real ICT head.
  list(APPEND XF_SKIN_TEST_DEPS xf::assets)
  set(XF_SKIN_TEST_DEFS XF_HAVE_ASSET_LOADER=1)
endif()
xf_add_test(xf_skin_tests SOURCES spectra_test.cpp model_test.cpp blush_test.cpp flush_test.cpp DEPS ${XF_SKIN_TEST_DEPS})
target_compile_definitions(xf_skin_tests PRIVATE ${XF_SKIN_TEST_DEFS})
