xf_add_test(xf_assets_tests
  SOURCES loader_test.cpp regions_test.cpp
  DEPS xf::assets)
