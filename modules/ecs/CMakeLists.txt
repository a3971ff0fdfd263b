# xf::ecs — entities, sparse-set storage, views and owning groups, resources, command buffer,
# staged schedule, fixed-step clock, state hash and snapshot/restore, the world's worker threads.
xf_add_library(ecs
  SOURCES src/entity.cpp src/world.cpp src/schedule.cpp src/clock.cpp src/snapshot.cpp src/workers.cpp
  DEPS xf::math xf::jobs glm::glm)
