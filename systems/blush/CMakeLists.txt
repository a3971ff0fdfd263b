# xf::system_blush — the blush stage: runs xf::blush per character (emotion → per-region blood →
# per-vertex skin colour).
xf_add_system(blush SOURCES blush_system.cpp DEPS xf::ecs xf::components xf::blush)
