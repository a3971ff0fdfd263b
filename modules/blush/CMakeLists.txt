# xf::blush — blood in the face without the ECS: the regions' blush dynamics, their blending across
# the head, and the per-vertex colour from the spectral skin table (xf::skin). Works on the
# component structs (SkinTone, Emotion); systems/blush runs it per character.
xf_add_library(blush SOURCES src/dynamics.cpp src/shading.cpp DEPS xf::components xf::skin xf::assets glm::glm)
