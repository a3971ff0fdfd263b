# xf::system_render — the render stage: reads Face, SkinColor, SkinTone (its colour at rest, from
# xf::blush's skin table), Emotion (and the fluid's particles and wetness when that module is built)
# and draws them with xf::render. Changes nothing.
set(XF_SYSTEM_RENDER_DEPS xf::ecs xf::components xf::beads xf::surface xf::render xf::blush)
if(TARGET xf::fluid)
  list(APPEND XF_SYSTEM_RENDER_DEPS xf::fluid)
endif()
xf_add_system(render SOURCES render_system.cpp DEPS ${XF_SYSTEM_RENDER_DEPS})
