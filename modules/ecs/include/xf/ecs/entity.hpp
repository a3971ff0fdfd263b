#pragma once
// Entity handles: a 32-bit slot index plus a 32-bit generation. Destroying an entity bumps the
// slot's generation, so an old handle to a recycled slot no longer compares alive: stale handles
// are detected, never silently aliased to the new occupant.
#include <cstdint>
#include <limits>
#include <tuple>
#include <vector>

namespace xf {

struct Entity {
  static constexpr std::uint32_t null_index = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t index = null_index;
  std::uint32_t generation = 0;

  [[nodiscard]] constexpr bool is_null() const { return index == null_index; }
  friend constexpr bool operator==(Entity, Entity) = default;
  friend constexpr auto operator<=>(Entity, Entity) = default;
};

inline constexpr Entity null_entity{};

constexpr auto xf_fields(const Entity*) { return std::tuple{&Entity::index, &Entity::generation}; }

// Allocates slots. Freed slots are reused last-freed-first (a stack), so the id handed out is a
// function of the sequence of create/destroy calls alone. A slot whose generation would wrap is
// retired instead of reused.
class EntityRegistry {
 public:
  Entity create();
  // Returns false (and does nothing) for a stale or null handle.
  bool destroy(Entity e);
  [[nodiscard]] bool alive(Entity e) const {
    return e.index < generations_.size() && generations_[e.index] == e.generation && (alive_bits_[e.index] != 0);
  }
  [[nodiscard]] std::size_t alive_count() const { return alive_count_; }
  [[nodiscard]] std::size_t slot_count() const { return generations_.size(); }
  void reserve(std::size_t n);
  void clear();

  // Alive entities in slot order (the defined order used by hashing and snapshots).
  template <class F>
  void each_alive(F&& f) const {
    for (std::uint32_t i = 0; i < generations_.size(); ++i)
      if (alive_bits_[i] != 0) f(Entity{i, generations_[i]});
  }

  // Raw state for snapshots.
  std::vector<std::uint32_t> generations_;
  std::vector<std::uint8_t> alive_bits_;
  std::vector<std::uint32_t> free_list_;
  std::size_t alive_count_ = 0;
};

}  // namespace xf
