# xf::system_eyes — the eyes stage: emotion → pupil, sclera redness, tear film, over time.
xf_add_system(eyes SOURCES eye_dynamics.cpp eyes_system.cpp DEPS xf::ecs xf::components)
