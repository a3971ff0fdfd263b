# xf::system_fluid — the emit, sph_step and surface_constraint stages, and install_fluid().
xf_add_system(fluid
  SOURCES install_fluid.cpp emit_system.cpp sph_step_system.cpp surface_constraint_system.cpp surface.cpp face_collider.cpp face_groups.cpp
  DEPS xf::ecs xf::components xf::assets xf::fluid xf::beads xf::math glm::glm)
