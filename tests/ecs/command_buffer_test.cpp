#include <gtest/gtest.h>

#include "xf/ecs/world.hpp"

namespace {
struct Tag {
  int order = 0;
};
constexpr auto xf_fields(const Tag*) { return std::tuple{&Tag::order}; }
}  // namespace

TEST(CommandBuffer, ChangesAreDeferredUntilApplied) {
  xf::World w;
  w.register_component<Tag>("Tag");
  const auto e = w.commands().create();
  w.commands().add<Tag>(e, Tag{1});
  EXPECT_FALSE(w.has<Tag>(e)) << "nothing changes before the buffer is applied";
  EXPECT_EQ(w.storage<Tag>().size(), 0u);
  w.apply_commands();
  EXPECT_TRUE(w.has<Tag>(e));
  EXPECT_EQ(w.commands().pending(), 0u);
}

TEST(CommandBuffer, AppliesInRecordedOrder) {
  xf::World w;
  w.register_component<Tag>("Tag");
  auto& cmd = w.commands();
  const auto a = cmd.create();
  const auto b = cmd.create();
  cmd.add<Tag>(a, Tag{1});
  cmd.add<Tag>(b, Tag{2});
  cmd.add<Tag>(a, Tag{3});  // later add replaces the earlier one
  cmd.remove<Tag>(b);
  cmd.add<Tag>(b, Tag{4});  // re-added after the remove
  w.apply_commands();
  EXPECT_EQ(w.get<Tag>(a).order, 3);
  EXPECT_EQ(w.get<Tag>(b).order, 4);
  // Dense order follows the order the adds were applied: a first, then b.
  EXPECT_EQ(w.storage<Tag>().entities().front(), a);
}

TEST(CommandBuffer, CommandsOnDestroyedEntitiesAreSkippedAndCounted) {
  xf::World w;
  w.register_component<Tag>("Tag");
  auto& cmd = w.commands();
  const auto e = cmd.create();
  cmd.destroy(e);
  cmd.add<Tag>(e, Tag{1});
  cmd.destroy(e);
  w.apply_commands();
  EXPECT_FALSE(w.alive(e));
  EXPECT_EQ(cmd.skipped_total(), 2u);
}

TEST(CommandBuffer, DestroyDuringIterationIsSafeThroughTheBuffer) {
  xf::World w;
  w.register_component<Tag>("Tag");
  for (int i = 0; i < 10; ++i) w.add<Tag>(w.create(), Tag{i});
  w.view<Tag>().each([&](xf::Entity e, Tag& t) {
    if (t.order % 2 == 0) w.commands().destroy(e);
  });
  EXPECT_EQ(w.storage<Tag>().size(), 10u);
  w.apply_commands();
  EXPECT_EQ(w.storage<Tag>().size(), 5u);
  w.view<const Tag>().each([](const Tag& t) { EXPECT_EQ(t.order % 2, 1); });
}
