#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "xf/ecs/world.hpp"
#include "xf/math/rng.hpp"

namespace {
struct A {
  int v = 0;
};
struct B {
  float v = 0;
};
struct C {
  double v = 0;
};
constexpr auto xf_fields(const A*) { return std::tuple{&A::v}; }
constexpr auto xf_fields(const B*) { return std::tuple{&B::v}; }
constexpr auto xf_fields(const C*) { return std::tuple{&C::v}; }

struct Registered : ::testing::Test {
  xf::World w;
  void SetUp() override {
    w.register_component<A>("A");
    w.register_component<B>("B");
    w.register_component<C>("C");
  }
};

template <class... Ts>
std::set<std::uint32_t> visited(xf::World& w) {
  std::set<std::uint32_t> out;
  w.view<Ts...>().each([&](xf::Entity e, Ts&...) { EXPECT_TRUE(out.insert(e.index).second) << "visited twice"; });
  return out;
}
}  // namespace

TEST_F(Registered, AddGetHasRemove) {
  const auto e = w.create();
  w.add<A>(e, 7);
  EXPECT_TRUE(w.has<A>(e));
  EXPECT_FALSE(w.has<B>(e));
  EXPECT_EQ(w.get<A>(e).v, 7);
  w.add<A>(e, 9);  // adding again replaces the value
  EXPECT_EQ(w.get<A>(e).v, 9);
  EXPECT_EQ(w.storage<A>().size(), 1u);
  EXPECT_TRUE(w.remove<A>(e));
  EXPECT_FALSE(w.remove<A>(e));
  EXPECT_FALSE(w.has<A>(e));
}

TEST_F(Registered, UnregisteredComponentIsAClearError) {
  struct Unlisted {
    int x;
  };
  const auto e = w.create();
  try {
    w.add<Unlisted>(e, 1);
    FAIL() << "expected an error";
  } catch (const std::logic_error& err) {
    EXPECT_NE(std::string(err.what()).find("not registered"), std::string::npos);
  }
}

TEST_F(Registered, DuplicateRegistrationIsAnError) {
  EXPECT_THROW(w.register_component<A>("A2"), std::logic_error);
  struct D {
    int v;
  };
  EXPECT_THROW(w.register_component<D>("A", xf::Persistence::transient), std::logic_error);
}

// A view visits exactly the entities that have all its components, whatever the history.
TEST_F(Registered, ViewVisitsExactlyMatchingEntitiesAfterRandomHistory) {
  xf::Pcg32 rng = xf::Pcg32::seeded(7);
  std::vector<xf::Entity> live;
  std::map<std::uint32_t, std::array<bool, 3>> model;
  for (int step = 0; step < 5000; ++step) {
    const std::uint32_t op = rng.below(10);
    if (op < 2 || live.empty()) {
      const auto e = w.create();
      live.push_back(e);
      model[e.index] = {false, false, false};
    } else {
      const std::size_t k = rng.below(static_cast<std::uint32_t>(live.size()));
      const xf::Entity e = live[k];
      const std::uint32_t which = rng.below(3);
      if (op == 2) {
        w.destroy(e);
        model.erase(e.index);
        live.erase(live.begin() + static_cast<std::ptrdiff_t>(k));
      } else if (op < 7) {
        if (which == 0) w.add<A>(e, step);
        if (which == 1) w.add<B>(e, static_cast<float>(step));
        if (which == 2) w.add<C>(e, step * 0.5);
        model[e.index][which] = true;
      } else {
        if (which == 0) w.remove<A>(e);
        if (which == 1) w.remove<B>(e);
        if (which == 2) w.remove<C>(e);
        model[e.index][which] = false;
      }
    }
  }
  auto expect = [&](std::array<bool, 3> need) {
    std::set<std::uint32_t> out;
    for (const auto& [idx, has] : model)
      if ((!need[0] || has[0]) && (!need[1] || has[1]) && (!need[2] || has[2])) out.insert(idx);
    return out;
  };
  EXPECT_EQ((visited<A>(w)), expect({true, false, false}));
  EXPECT_EQ((visited<A, B>(w)), expect({true, true, false}));
  EXPECT_EQ((visited<B, C>(w)), expect({false, true, true}));
  EXPECT_EQ((visited<A, B, C>(w)), expect({true, true, true}));
  // Range-for visits the same set.
  std::set<std::uint32_t> ranged;
  for (auto [e, a, b, c] : w.view<const A, B, const C>()) {
    (void)a, (void)b, (void)c;
    ranged.insert(e.index);
  }
  EXPECT_EQ(ranged, expect({true, true, true}));
}

TEST_F(Registered, IterationOrderIsAFunctionOfOperationsOnly) {
  auto run = [](xf::World& world) {
    std::vector<xf::Entity> es;
    for (int i = 0; i < 100; ++i) {
      es.push_back(world.create());
      world.add<A>(es.back(), i);
    }
    for (int i = 0; i < 100; i += 3) world.remove<A>(es[static_cast<std::size_t>(i)]);
    for (int i = 0; i < 100; i += 7) world.destroy(es[static_cast<std::size_t>(i)]);
    std::vector<int> order;
    world.view<const A>().each([&](const A& a) { order.push_back(a.v); });
    return order;
  };
  xf::World other;
  other.register_component<A>("A");
  const auto first = run(w);
  EXPECT_EQ(first, run(other));
  // Documented order: removal moves the last element into the hole (swap-and-pop).
  xf::World small;
  small.register_component<A>("A");
  std::vector<xf::Entity> es;
  for (int i = 0; i < 4; ++i) {
    es.push_back(small.create());
    small.add<A>(es.back(), i);
  }
  small.remove<A>(es[1]);
  std::vector<int> order;
  small.view<const A>().each([&](const A& a) { order.push_back(a.v); });
  EXPECT_EQ(order, (std::vector<int>{0, 3, 2}));
}

TEST_F(Registered, ConstWorldViewIsReadOnly) {
  const auto e = w.create();
  w.add<A>(e, 3);
  const xf::World& cw = w;
  int sum = 0;
  cw.view<const A>().each([&](const A& a) { sum += a.v; });
  EXPECT_EQ(sum, 3);
  static_assert(std::is_same_v<decltype(std::get<1>(*cw.view<const A>().begin())), const A&>);
}

TEST_F(Registered, OwningGroupKeepsMembersPackedAndAligned) {
  auto group = w.group<A, B>();
  xf::Pcg32 rng = xf::Pcg32::seeded(3);
  std::vector<xf::Entity> es;
  for (int i = 0; i < 2000; ++i) {
    const auto e = w.create();
    es.push_back(e);
    if (rng.below(2) != 0u) w.add<A>(e, i);
    if (rng.below(2) != 0u) w.add<B>(e, static_cast<float>(i));
  }
  for (int i = 0; i < 600; ++i) {
    const auto e = es[rng.below(static_cast<std::uint32_t>(es.size()))];
    switch (rng.below(3)) {
      case 0:
        w.remove<A>(e);
        break;
      case 1:
        w.remove<B>(e);
        break;
      default:
        w.destroy(e);
        break;
    }
  }
  std::set<std::uint32_t> via_group;
  group.each([&](xf::Entity e, A& a, B& b) {
    EXPECT_EQ(&a, &w.get<A>(e));
    EXPECT_EQ(&b, &w.get<B>(e));
    via_group.insert(e.index);
  });
  EXPECT_EQ(via_group, (visited<A, B>(w)));
  EXPECT_EQ(group.size(), via_group.size());
  // Members sit at the front of both storages, index-aligned.
  for (std::size_t i = 0; i < group.size(); ++i) EXPECT_EQ(w.storage<A>().entities()[i], w.storage<B>().entities()[i]);
}

TEST_F(Registered, StorageCannotJoinTwoGroups) {
  (void)w.group<A, B>();
  EXPECT_THROW((void)(w.group<B, C>()), std::logic_error);
}
