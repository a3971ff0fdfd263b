# xf::system_eyes — the eyes stage: runs xf::eyes per character (emotion → pupil, sclera redness,
# tear film, over time).
xf_add_system(eyes SOURCES eyes_system.cpp DEPS xf::ecs xf::components xf::eyes)
