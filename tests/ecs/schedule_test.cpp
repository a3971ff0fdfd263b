#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "xf/ecs/clock.hpp"
#include "xf/ecs/schedule.hpp"
#include "xf/ecs/world.hpp"

namespace {
struct RunLog {
  std::vector<std::string> entries;
};
struct Marker {
  int v = 0;
};
constexpr auto xf_fields(const Marker*) { return std::tuple{&Marker::v}; }

xf::SystemFn logger(std::string name) {
  return [name](xf::World& w) { w.resource<RunLog>().entries.push_back(name); };
}
void free_system(xf::World& w) { w.resource<RunLog>().entries.push_back("free"); }
}  // namespace

TEST(Schedule, StagesRunInTheFixedOrderAndSystemsInRegistrationOrder) {
  xf::World w;
  w.set_resource<RunLog>("log", {});
  xf::Schedule s;
  EXPECT_EQ(s.stage_names(), (std::vector<std::string>{"gameplay", "expression", "emit", "sph_step",
                                                       "surface_constraint", "blush", "render"}));
  // Registered out of stage order, on purpose.
  s.add_system("blush", "blush_a", logger("blush_a"));
  s.add_system("gameplay", "game_b", logger("game_b"));
  s.add_system("gameplay", "game_a", logger("game_a"));
  s.add_system("sph_step", "sph", logger("sph"));
  s.add_system("surface_constraint", "surf", logger("surf"));
  s.add_system("emit", "emit", logger("emit"));
  s.add_system("expression", "expr", logger("expr"));
  s.add_render_system("draw", [](const xf::World&) {});
  s.run_tick(w);
  EXPECT_EQ(w.resource<RunLog>().entries,
            (std::vector<std::string>{"game_b", "game_a", "expr", "emit", "sph", "surf", "blush_a"}));
}

TEST(Schedule, CustomStagesGoBeforeOrAfterANamedStage) {
  xf::World w;
  w.set_resource<RunLog>("log", {});
  xf::Schedule s;
  s.add_stage_after("emit", "my_forces");
  s.add_stage_before("gameplay", "input");
  s.add_system("my_forces", "wind", logger("wind"));
  s.add_system("input", "read_pad", logger("read_pad"));
  s.add_system("emit", "emit", logger("emit"));
  s.add_system("sph_step", "sph", logger("sph"));
  s.run_tick(w);
  EXPECT_EQ(w.resource<RunLog>().entries, (std::vector<std::string>{"read_pad", "emit", "wind", "sph"}));
  EXPECT_EQ(s.stage_names()[0], "input");
}

TEST(Schedule, UnknownStageAndDuplicatesAreClearErrors) {
  xf::Schedule s;
  try {
    s.add_system("physics", "x", logger("x"));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown stage 'physics'"), std::string::npos) << e.what();
  }
  s.add_system("emit", "once", logger("once"));
  EXPECT_THROW(s.add_system("blush", "once", logger("once")), std::logic_error);
  s.add_system("emit", "free", &free_system);
  EXPECT_THROW(s.add_system("blush", "free_again", &free_system), std::logic_error)
      << "the same function registered twice under another name";
  EXPECT_THROW(s.add_system("render", "r", logger("r")), std::invalid_argument);
  EXPECT_THROW(s.add_stage_after("nowhere", "x"), std::invalid_argument);
  EXPECT_THROW(s.add_stage_after("emit", "emit"), std::logic_error);
}

TEST(Schedule, CommandsApplyAtTheEndOfEachStage) {
  xf::World w;
  w.register_component<Marker>("Marker");
  w.set_resource<RunLog>("log", {});
  xf::Schedule s;
  s.add_system("emit", "spawn", [](xf::World& world) {
    const auto e = world.commands().create();
    world.commands().add<Marker>(e, Marker{1});
  });
  s.add_system("emit", "same_stage_sees_nothing", [](xf::World& world) {
    world.resource<RunLog>().entries.push_back("emit:" + std::to_string(world.storage<Marker>().size()));
  });
  s.add_system("sph_step", "next_stage_sees_it", [](xf::World& world) {
    world.resource<RunLog>().entries.push_back("sph:" + std::to_string(world.storage<Marker>().size()));
  });
  s.run_tick(w);
  EXPECT_EQ(w.resource<RunLog>().entries, (std::vector<std::string>{"emit:0", "sph:1"}));
}

TEST(Schedule, RunFrameRunsDueTicksThenRender) {
  xf::World w;
  xf::install_core(w, 1);
  w.set_resource<RunLog>("log", {});
  xf::Schedule s;
  s.add_system("gameplay", "tick", logger("tick"));
  int renders = 0;
  s.add_render_system("draw", [&](const xf::World& world) {
    ++renders;
    EXPECT_GE(xf::clock(world).alpha(), 0.0f);
  });
  EXPECT_EQ(xf::run_frame(w, s, 40'000'000), 2u);  // 40 ms at 60 Hz: two ticks, 6.67 ms left over
  EXPECT_EQ(renders, 1);
  EXPECT_EQ(w.resource<RunLog>().entries.size(), 2u);
  EXPECT_EQ(xf::clock(w).tick, 2u);
}
