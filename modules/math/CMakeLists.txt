# xf::math — deterministic building blocks: a PCG32 random generator with our own integer-to-float
# mapping, and a 64-bit hash for state hashing. Nothing here depends on the platform's std::hash or
# std::*_distribution, whose results differ between standard libraries.
xf_add_library(math SOURCES src/hash.cpp DEPS glm::glm)
