# xf::system_fluid — the emit, sph_step and surface_constraint stages (and drying), install_fluid().
xf_add_system(fluid
  SOURCES install_fluid.cpp emit_system.cpp sph_step_system.cpp surface_constraint_system.cpp
  DEPS xf::ecs xf::components xf::assets xf::surface xf::fluid xf::beads xf::emission xf::math glm::glm)
