# xf::beads — the sweat bead field without the ECS: pores on the skin secrete into beads that grow,
# merge with their neighbours and, once a bead holds the hand-over volume, are handed to the SPH;
# drops on the skin sweep up the beads they touch. Mass is conserved between the field and the
# particles.
xf_add_library(beads SOURCES src/bead_field.cpp DEPS xf::fluid glm::glm)
