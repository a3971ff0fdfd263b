#include <gtest/gtest.h>

#include "xf/ecs/world.hpp"

namespace {
struct Position { float x = 0, y = 0; };
constexpr auto xf_fields(const Position*) { return std::tuple{&Position::x, &Position::y}; }
}  // namespace

TEST(Entity, DestroyedHandleIsStaleAfterRecycling) {
  xf::World w;
  w.register_component<Position>("Position");
  const xf::Entity a = w.create();
  w.add<Position>(a, 1.0f, 2.0f);
  ASSERT_TRUE(w.destroy(a));
  const xf::Entity b = w.create();
  EXPECT_EQ(b.index, a.index);
  EXPECT_NE(b.generation, a.generation);
  EXPECT_FALSE(w.alive(a));
  EXPECT_FALSE(w.has<Position>(a));
}
