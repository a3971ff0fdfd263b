#pragma once
// Structural changes requested while systems run (create, destroy, add, remove) are recorded here
// and applied at the end of the stage, in the order they were recorded — never in the middle of a
// system's iteration. create() hands out the entity id at once (so later commands can refer to it);
// the new entity has no components, and so is in no view, until the buffer is applied.
// A command whose entity has been destroyed by the time it applies is skipped and counted.
#include <cstddef>
#include <functional>
#include <vector>

#include "xf/ecs/entity.hpp"

namespace xf {

class World;

class CommandBuffer {
 public:
  explicit CommandBuffer(World& world) : world_(world) {}
  Entity create();
  void destroy(Entity e);
  template <class T>
  void add(Entity e, T value);
  template <class T>
  void remove(Entity e);

  void apply(World& world);
  // Drops everything recorded and not yet applied (restore() does this).
  void discard() { commands_.clear(); }
  [[nodiscard]] std::size_t pending() const { return commands_.size(); }
  [[nodiscard]] std::size_t skipped_total() const { return skipped_; }

 private:
  World& world_;
  std::vector<std::function<bool(World&)>> commands_;
  std::size_t skipped_ = 0;
};

}  // namespace xf
