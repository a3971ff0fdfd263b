# xf::emission — what a FluidEmitter does each tick without the ECS (drive, sources, the sweat bead
# field's step); works on the FluidEmitter component. systems/fluid's emit stage runs it.
xf_add_library(emission SOURCES src/emitter.cpp DEPS xf::components xf::beads xf::surface xf::assets xf::math glm::glm)
