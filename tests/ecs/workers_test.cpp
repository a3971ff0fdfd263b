// The world's worker threads (xf/ecs/workers.hpp): one pool per world, kept or replaced by size.
#include <gtest/gtest.h>

#include <xf/ecs/workers.hpp>
#include <xf/ecs/world.hpp>

namespace xf {
namespace {

TEST(Workers, AWorldHasNoPoolUntilOneIsInstalled) {
  World world;
  EXPECT_EQ(workers(world), nullptr) << "systems then run on the caller's thread";
  jobs::WorkerPool& pool = install_workers(world, 3);
  EXPECT_EQ(workers(world), &pool);
  EXPECT_EQ(pool.threads(), 3u);
}

TEST(Workers, InstallingTheSameCountKeepsThePoolAndAnotherCountReplacesIt) {
  World world;
  jobs::WorkerPool* first = &install_workers(world, 2);
  EXPECT_EQ(&install_workers(world, 2), first) << "a second system asking for the same threads shares them";
  jobs::WorkerPool& other = install_workers(world, 4);
  EXPECT_EQ(other.threads(), 4u);
  EXPECT_EQ(workers(world), &other);
  EXPECT_EQ(install_workers(world, 0).threads(), 1u) << "0 threads counts as the caller's alone";
}

}  // namespace
}  // namespace xf
