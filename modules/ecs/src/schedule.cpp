#include "xf/ecs/schedule.hpp"

#include <stdexcept>

#include "xf/ecs/world.hpp"

namespace xf {

Schedule::Schedule() {
  for (std::string_view name :
       {stage::gameplay, stage::expression, stage::emit, stage::sph_step, stage::surface_constraint, stage::blush})
    stages_.push_back(Stage{std::string(name), {}});
}

Schedule::Stage& Schedule::find_stage(std::string_view name) {
  for (Stage& s : stages_)
    if (s.name == name) return s;
  if (name == stage::render)
    throw std::invalid_argument(
        "xf::Schedule: the render stage takes render systems (add_render_system), which read only");
  std::string known;
  for (const Stage& s : stages_) known += (known.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument("xf::Schedule: unknown stage '" + std::string(name) + "' (stages: " + known +
                              ", render)");
}

void Schedule::check_new_system(const std::string& name, const void* identity) const {
  if (name.empty()) throw std::invalid_argument("xf::Schedule: a system needs a name");
  for (const Stage& s : stages_)
    for (const System& sys : s.systems) {
      if (sys.name == name)
        throw std::logic_error("xf::Schedule: system '" + name + "' is already registered in stage '" + s.name + "'");
      if (identity != nullptr && sys.identity == identity)
        throw std::logic_error("xf::Schedule: the function registered as '" + name + "' is already registered as '" +
                               sys.name + "' in stage '" + s.name + "'");
    }
  for (const RenderSystem& sys : render_systems_) {
    if (sys.name == name)
      throw std::logic_error("xf::Schedule: system '" + name + "' is already registered in stage 'render'");
    if (identity != nullptr && sys.identity == identity)
      throw std::logic_error("xf::Schedule: the function registered as '" + name + "' is already registered as '" +
                             sys.name + "' in stage 'render'");
  }
}

void Schedule::add_system_impl(std::string_view stage_name, std::string system_name, SystemFn fn,
                               const void* identity) {
  Stage& s = find_stage(stage_name);
  check_new_system(system_name, identity);
  if (!fn) throw std::invalid_argument("xf::Schedule: system '" + system_name + "' has no function");
  s.systems.push_back(System{std::move(system_name), std::move(fn), identity});
}

void Schedule::add_render_system_impl(std::string system_name, RenderSystemFn fn, const void* identity) {
  check_new_system(system_name, identity);
  if (!fn) throw std::invalid_argument("xf::Schedule: render system '" + system_name + "' has no function");
  render_systems_.push_back(RenderSystem{std::move(system_name), std::move(fn), identity});
}

void Schedule::add_system(std::string_view stage_name, std::string system_name, void (*fn)(World&)) {
  add_system_impl(stage_name, std::move(system_name), fn ? SystemFn(fn) : SystemFn(),
                  reinterpret_cast<const void*>(fn));
}

void Schedule::add_render_system(std::string system_name, void (*fn)(const World&)) {
  add_render_system_impl(std::move(system_name), fn ? RenderSystemFn(fn) : RenderSystemFn(),
                         reinterpret_cast<const void*>(fn));
}

void Schedule::insert_stage(std::string_view existing, std::string name, int offset) {
  if (name == stage::render) throw std::invalid_argument("xf::Schedule: 'render' is reserved");
  for (const Stage& s : stages_)
    if (s.name == name) throw std::logic_error("xf::Schedule: stage '" + name + "' already exists");
  Stage& anchor = find_stage(existing);
  const auto pos = (&anchor - stages_.data()) + offset;
  stages_.insert(stages_.begin() + pos, Stage{std::move(name), {}});
}

void Schedule::add_stage_before(std::string_view existing, std::string name) {
  insert_stage(existing, std::move(name), 0);
}
void Schedule::add_stage_after(std::string_view existing, std::string name) {
  insert_stage(existing, std::move(name), 1);
}

void Schedule::run_tick(World& world) const {
  for (const Stage& s : stages_) {
    for (const System& sys : s.systems) sys.fn(world);
    world.apply_commands();
  }
}

void Schedule::run_render(const World& world) const {
  for (const RenderSystem& sys : render_systems_) sys.fn(world);
}

std::vector<std::string> Schedule::stage_names() const {
  std::vector<std::string> names;
  for (const Stage& s : stages_) names.push_back(s.name);
  names.emplace_back(stage::render);
  return names;
}

std::vector<std::string> Schedule::system_names(std::string_view stage_name) const {
  std::vector<std::string> names;
  if (stage_name == stage::render) {
    for (const RenderSystem& sys : render_systems_) names.push_back(sys.name);
    return names;
  }
  for (const System& sys : const_cast<Schedule*>(this)->find_stage(stage_name).systems) names.push_back(sys.name);
  return names;
}

}  // namespace xf
