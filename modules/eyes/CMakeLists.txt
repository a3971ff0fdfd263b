# xf::eyes — what emotion does to the eyes over time without the ECS (pupil, sclera redness, tear
# film). Works on the component structs (Eyes, Emotion); systems/eyes runs it per character.
xf_add_library(eyes SOURCES src/eye_dynamics.cpp DEPS xf::components)
