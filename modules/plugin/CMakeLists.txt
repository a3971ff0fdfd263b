# xf::extreme_face — the plugin: one function that installs every ExtremeFace component, resource
# and system into a world and schedule, in stage order. This is the target a game links.
set(XF_PLUGIN_DEPS xf::ecs xf::components xf::assets)
foreach(dep assets facs fluid skin system_expression system_fluid system_blush)
  if(TARGET xf::${dep})
    list(APPEND XF_PLUGIN_DEPS xf::${dep})
  endif()
endforeach()
xf_add_library(extreme_face SOURCES src/plugin.cpp DEPS ${XF_PLUGIN_DEPS})
