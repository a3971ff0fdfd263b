#pragma once
// The staged schedule. A fixed tick runs the simulation stages in a fixed order —
//   gameplay → expression → emit → sph_step → surface_constraint → blush
// — and a frame then runs the `render` stage once, with read-only access to the world.
// Within a stage, systems run in the order they were registered; ordering is chosen per stage
// (by where a system is added), never by pairwise links. The world's command buffer is applied at
// the end of every stage, so structural changes made by one stage are visible to the next.
// A game adds its own systems to any stage and can add whole stages before or after a named one.
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace xf {

class World;

using SystemFn = std::function<void(World&)>;
using RenderSystemFn = std::function<void(const World&)>;

namespace stage {
inline constexpr std::string_view gameplay = "gameplay";
inline constexpr std::string_view expression = "expression";
inline constexpr std::string_view emit = "emit";
inline constexpr std::string_view sph_step = "sph_step";
inline constexpr std::string_view surface_constraint = "surface_constraint";
inline constexpr std::string_view blush = "blush";
inline constexpr std::string_view render = "render";
}  // namespace stage

class Schedule {
 public:
  Schedule();  // the six simulation stages and the render stage

  // Errors (std::invalid_argument / std::logic_error): unknown stage, a system name or function
  // already registered, a simulation system in `render` or a render system elsewhere.
  // Plain functions are identified by address, so the same function cannot be added twice under
  // two names; callables (lambdas, std::function) by name only.
  void add_system(std::string_view stage_name, std::string system_name, void (*fn)(World&));
  template <class F>
  requires(!std::is_pointer_v<std::decay_t<F>> &&
           std::is_invocable_v<F&, World&>) void add_system(std::string_view stage_name, std::string system_name,
                                                            F&& fn) {
    add_system_impl(stage_name, std::move(system_name), SystemFn(std::forward<F>(fn)), nullptr);
  }
  void add_render_system(std::string system_name, void (*fn)(const World&));
  template <class F>
  requires(!std::is_pointer_v<std::decay_t<F>> &&
           std::is_invocable_v<F&, const World&>) void add_render_system(std::string system_name, F&& fn) {
    add_render_system_impl(std::move(system_name), RenderSystemFn(std::forward<F>(fn)), nullptr);
  }
  void add_stage_before(std::string_view existing, std::string name);
  void add_stage_after(std::string_view existing, std::string name);

  // One fixed tick: every simulation stage in order, commands applied after each stage.
  void run_tick(World& world) const;
  // The per-frame render stage (reads only).
  void run_render(const World& world) const;

  [[nodiscard]] std::vector<std::string> stage_names() const;
  [[nodiscard]] std::vector<std::string> system_names(std::string_view stage_name) const;

 private:
  struct System {
    std::string name;
    SystemFn fn;
    const void* identity = nullptr;  // the function's address, when it is a plain function
  };
  struct Stage {
    std::string name;
    std::vector<System> systems;
  };
  void add_system_impl(std::string_view stage_name, std::string system_name, SystemFn fn, const void* identity);
  void add_render_system_impl(std::string system_name, RenderSystemFn fn, const void* identity);
  Stage& find_stage(std::string_view name);
  void check_new_system(const std::string& name, const void* identity) const;
  void insert_stage(std::string_view existing, std::string name, int offset);

  std::vector<Stage> stages_;
  struct RenderSystem {
    std::string name;
    RenderSystemFn fn;
    const void* identity = nullptr;
  };
  std::vector<RenderSystem> render_systems_;
};

}  // namespace xf
