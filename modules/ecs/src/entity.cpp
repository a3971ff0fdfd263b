#include "xf/ecs/entity.hpp"

#include <stdexcept>

namespace xf {

Entity EntityRegistry::create() {
  if (!free_list_.empty()) {
    const std::uint32_t index = free_list_.back();
    free_list_.pop_back();
    alive_bits_[index] = 1;
    ++alive_count_;
    return Entity{index, generations_[index]};
  }
  if (generations_.size() >= Entity::null_index) throw std::length_error("xf::ecs: entity index space exhausted");
  const auto index = static_cast<std::uint32_t>(generations_.size());
  generations_.push_back(0);
  alive_bits_.push_back(1);
  ++alive_count_;
  return Entity{index, 0};
}

bool EntityRegistry::destroy(Entity e) {
  if (!alive(e)) return false;
  alive_bits_[e.index] = 0;
  --alive_count_;
  // Retire the slot rather than let the generation wrap around to a value an old handle holds.
  if (generations_[e.index] == std::numeric_limits<std::uint32_t>::max()) return true;
  ++generations_[e.index];
  free_list_.push_back(e.index);
  return true;
}

void EntityRegistry::reserve(std::size_t n) {
  generations_.reserve(n);
  alive_bits_.reserve(n);
  free_list_.reserve(n);
}

void EntityRegistry::clear() {
  generations_.clear();
  alive_bits_.clear();
  free_list_.clear();
  alive_count_ = 0;
}

}  // namespace xf
