#include <gtest/gtest.h>

#include <set>

#include "xf/ecs/world.hpp"

namespace {
struct Position {
  float x = 0, y = 0;
};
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
  EXPECT_TRUE(w.alive(b));
  EXPECT_FALSE(w.has<Position>(a));
  EXPECT_FALSE(w.has<Position>(b)) << "a recycled slot must not inherit the old entity's components";
}

TEST(Entity, StaleHandleOperationsAreRejectedNotAliased) {
  xf::World w;
  w.register_component<Position>("Position");
  const xf::Entity a = w.create();
  w.destroy(a);
  const xf::Entity b = w.create();
  w.add<Position>(b, 5.0f, 6.0f);
  EXPECT_FALSE(w.destroy(a)) << "destroying through a stale handle must not destroy the new occupant";
  EXPECT_TRUE(w.alive(b));
  EXPECT_THROW(w.add<Position>(a, 1.0f, 1.0f), std::invalid_argument);
  EXPECT_THROW((void)w.get<Position>(a), std::out_of_range);
  EXPECT_EQ(w.try_get<Position>(a), nullptr);
  EXPECT_EQ(w.get<Position>(b).x, 5.0f);
}

TEST(Entity, NullHandleIsNeverAlive) {
  xf::World w;
  EXPECT_FALSE(w.alive(xf::null_entity));
  EXPECT_FALSE(w.destroy(xf::null_entity));
}

TEST(Entity, RecyclingOrderIsLastFreedFirst) {
  xf::World w;
  std::vector<xf::Entity> es;
  for (int i = 0; i < 5; ++i) es.push_back(w.create());
  w.destroy(es[1]);
  w.destroy(es[3]);
  EXPECT_EQ(w.create().index, 3u);
  EXPECT_EQ(w.create().index, 1u);
  EXPECT_EQ(w.create().index, 5u);
}

TEST(Entity, GenerationsNeverRepeatAcrossManyRecycles) {
  xf::World w;
  std::set<std::uint32_t> generations;
  xf::Entity e = w.create();
  for (int i = 0; i < 1000; ++i) {
    EXPECT_TRUE(generations.insert(e.generation).second);
    w.destroy(e);
    e = w.create();
    EXPECT_EQ(e.index, 0u);
  }
}

TEST(Entity, SlotAtMaximumGenerationIsRetired) {
  xf::EntityRegistry reg;
  const xf::Entity e = reg.create();
  reg.generations_[e.index] = std::numeric_limits<std::uint32_t>::max();
  const xf::Entity old{e.index, std::numeric_limits<std::uint32_t>::max()};
  ASSERT_TRUE(reg.destroy(old));
  const xf::Entity fresh = reg.create();
  EXPECT_NE(fresh.index, e.index) << "a slot whose generation would wrap must not be reused";
}
