# xf::beads — the sweat bead field without the ECS: pores on the skin secrete into beads that grow,
# merge with their neighbours and, once a bead holds a whole particle's volume, are handed to the
# SPH. Mass is conserved between the field and the particles it hands over.
xf_add_library(beads SOURCES src/bead_field.cpp DEPS glm::glm)
