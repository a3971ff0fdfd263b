#include "xf/ecs/world.hpp"

#include <atomic>
#include <string>

namespace xf {

namespace detail {
std::uint32_t next_type_id() {
  static std::atomic<std::uint32_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace detail

// --- storage --------------------------------------------------------------------------------------
void StorageBase::set_sparse(std::uint32_t entity_index, std::uint32_t pos) {
  const std::uint32_t page = entity_index >> page_bits;
  if (page >= sparse_.size()) sparse_.resize(page + 1);
  if (!sparse_[page]) {
    sparse_[page] = std::make_unique<std::array<std::uint32_t, page_size>>();
    sparse_[page]->fill(absent);
  }
  (*sparse_[page])[entity_index & (page_size - 1)] = pos;
}

void StorageBase::check_loaded_entities(const std::vector<Entity>& loaded, const EntityRegistry& registry) const {
  std::vector<bool> seen(registry.slot_count(), false);
  for (const Entity e : loaded) {
    if (!registry.alive(e))
      throw SnapshotError("xf snapshot: component '" + name_ + "' belongs to entity " + std::to_string(e.index) + "v" +
                          std::to_string(e.generation) + ", which is not alive in the snapshot");
    if (seen[e.index])
      throw SnapshotError("xf snapshot: component '" + name_ + "' appears twice for entity " + std::to_string(e.index));
    seen[e.index] = true;
  }
}

void StorageBase::swap_dense(std::uint32_t a, std::uint32_t b) {
  if (a == b) return;
  std::swap(entities_[a], entities_[b]);
  swap_values(a, b);
  set_sparse(entities_[a].index, a);
  set_sparse(entities_[b].index, b);
}

bool StorageBase::remove(Entity e) {
  if (!contains(e)) return false;
  if (owner_group != nullptr) owner_group->on_remove(e);
  const std::uint32_t pos = dense_index(e.index);
  const auto last = static_cast<std::uint32_t>(entities_.size() - 1);
  if (pos != last) {
    entities_[pos] = entities_[last];
    set_sparse(entities_[pos].index, pos);
  }
  pop_value_into(pos);
  entities_.pop_back();
  set_sparse(e.index, absent);
  return true;
}

// --- groups ---------------------------------------------------------------------------------------
void GroupBase::on_emplace(Entity e) {
  for (const StorageBase* s : owned)
    if (!s->contains(e)) return;
  if (owned.front()->dense_index(e.index) < size_) return;  // already a member
  const auto slot = static_cast<std::uint32_t>(size_);
  for (StorageBase* s : owned) s->swap_dense(s->dense_index(e.index), slot);
  ++size_;
}

void GroupBase::on_remove(Entity e) {
  for (const StorageBase* s : owned)
    if (!s->contains(e)) return;
  if (owned.front()->dense_index(e.index) >= size_) return;
  --size_;
  const auto slot = static_cast<std::uint32_t>(size_);
  for (StorageBase* s : owned) s->swap_dense(s->dense_index(e.index), slot);
}

// --- world ----------------------------------------------------------------------------------------
World::World() : commands_(*this) {}
World::~World() = default;

bool World::destroy(Entity e) {
  if (!entities_.alive(e)) return false;
  for (StorageBase* s : storage_order_) s->remove(e);
  entities_.destroy(e);
  return true;
}

void World::require_alive(Entity e, const char* what) const {
  if (!entities_.alive(e))
    throw std::invalid_argument(std::string("xf::World::") + what + ": entity " + std::to_string(e.index) + "v" +
                                std::to_string(e.generation) + " is not alive (stale or null handle)");
}

void World::check_unique_name(const std::string& name) const {
  for (const StorageBase* s : storage_order_)
    if (s->name() == name) throw std::logic_error("xf::World: the name '" + name + "' is already used by a component");
  for (const ResourceBase* r : resource_order_)
    if (r->name == name) throw std::logic_error("xf::World: the name '" + name + "' is already used by a resource");
}

void World::throw_missing(Entity e, const std::string& component) {
  throw std::out_of_range("xf::World::get: entity " + std::to_string(e.index) + "v" + std::to_string(e.generation) +
                          " has no '" + component + "' component (or is not alive)");
}

void World::throw_unregistered(const char* type) {
  throw std::logic_error(std::string("xf::World: component type ") + type +
                         " is not registered; call world.register_component<T>(\"Name\") first");
}

void World::throw_missing_resource(const char* type) {
  throw std::logic_error(std::string("xf::World: no resource of type ") + type + "; call world.set_resource first");
}

std::uint64_t World::hash_state() const {
  Hasher64 h;
  h.u64(entities_.alive_count());
  entities_.each_alive([&](Entity e) { hash_value(h, e); });
  for (const StorageBase* s : storage_order_)
    if (s->persistent()) s->hash(h);
  for (const ResourceBase* r : resource_order_)
    if (r->persistent) {
      h.string(r->name);
      r->hash(h);
    }
  return h.finish();
}

// --- command buffer -------------------------------------------------------------------------------
Entity CommandBuffer::create() { return world_.create(); }

void CommandBuffer::destroy(Entity e) {
  commands_.push_back([e](World& w) { return w.destroy(e); });
}

void CommandBuffer::apply(World& world) {
  // Commands recorded while applying (a hook that records more) run in this same pass, in order.
  for (std::size_t i = 0; i < commands_.size(); ++i) {
    auto command = std::move(commands_[i]);
    if (!command(world)) ++skipped_;
  }
  commands_.clear();
}

}  // namespace xf
