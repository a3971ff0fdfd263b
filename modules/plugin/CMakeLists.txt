# xf::extreme_face — the plugin: one function that installs every ExtremeFace component, resource
# and system into a world and schedule, in stage order. This is the target a game links.
xf_add_library(extreme_face SOURCES src/plugin.cpp
  DEPS xf::ecs xf::components xf::assets xf::facs xf::fluid xf::skin
       xf::system_expression xf::system_fluid xf::system_blush xf::system_eyes)
