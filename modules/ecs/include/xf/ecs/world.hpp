#pragma once
// The world: entities, component storages, owning groups, resources and the deferred command
// buffer. Systems are free functions `void system(World&)` (see schedule.hpp).
//
// Components and state resources are registered once, by a stable name, before use; the state hash
// and snapshots visit them in registration order. A component used before it is registered is a
// clear error, never a silently unhashed piece of state.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include "xf/ecs/command_buffer.hpp"
#include "xf/ecs/entity.hpp"
#include "xf/ecs/reflect.hpp"
#include "xf/ecs/storage.hpp"

namespace xf {

namespace detail {
std::uint32_t next_type_id();
// Process-local dense type index. Its values depend on first-use order and never enter the hash.
template <class T>
std::uint32_t type_id() {
  static const std::uint32_t id = next_type_id();
  return id;
}
}  // namespace detail

// Whether a component/resource is part of the simulation state (hashed and snapshotted).
enum class Persistence : std::uint8_t { state, transient };

class GroupBase {
 public:
  virtual ~GroupBase() = default;
  void on_emplace(Entity e);
  void on_remove(Entity e);
  [[nodiscard]] std::size_t size() const { return size_; }
  std::vector<StorageBase*> owned;
  std::size_t size_ = 0;
};

template <class... Ts>
class View;
template <class... Ts>
class Group;

class World {
 public:
  World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  World(World&&) = delete;
  World& operator=(World&&) = delete;
  ~World();

  // --- registration -------------------------------------------------------------------------
  template <class T>
  Storage<T>& register_component(std::string name, Persistence persistence = Persistence::state) {
    static_assert(std::is_move_constructible_v<T>, "components must be movable");
    if constexpr (!Reflected<T> && std::is_class_v<T>) {
      if (persistence == Persistence::state)
        throw std::logic_error("xf::World: state component '" + name +
                               "' has no field listing (constexpr auto xf_fields(const T*)); list its fields or "
                               "register it as Persistence::transient");
    }
    const std::uint32_t id = detail::type_id<T>();
    if (id < storages_.size() && storages_[id])
      throw std::logic_error("xf::World: component '" + name + "' registered twice");
    check_unique_name(name);
    if (storages_.size() <= id) storages_.resize(id + 1);
    auto storage = std::make_unique<Storage<T>>(std::move(name), persistence == Persistence::state);
    auto* raw = storage.get();
    storages_[id] = std::move(storage);
    storage_order_.push_back(raw);
    return *raw;
  }
  template <class T>
  [[nodiscard]] bool is_registered() const {
    const std::uint32_t id = detail::type_id<T>();
    return id < storages_.size() && storages_[id] != nullptr;
  }

  // --- entities -----------------------------------------------------------------------------
  Entity create() { return entities_.create(); }
  // Destroys e and all its components; false for a stale handle.
  bool destroy(Entity e);
  [[nodiscard]] bool alive(Entity e) const { return entities_.alive(e); }
  [[nodiscard]] std::size_t alive_count() const { return entities_.alive_count(); }
  [[nodiscard]] const EntityRegistry& entities() const { return entities_; }
  void reserve_entities(std::size_t n) { entities_.reserve(n); }

  // --- components ---------------------------------------------------------------------------
  template <class T, class... Args>
  T& add(Entity e, Args&&... args) {
    require_alive(e, "add");
    auto& s = storage<T>();
    if (s.contains(e)) {
      T& existing = s.get(e);
      existing = T{std::forward<Args>(args)...};
      return existing;
    }
    return s.emplace(e, std::forward<Args>(args)...);
  }
  template <class T>
  bool remove(Entity e) {
    return storage<T>().remove(e);
  }
  template <class T>
  [[nodiscard]] bool has(Entity e) const {
    return alive(e) && storage<T>().contains(e);
  }
  template <class T>
  [[nodiscard]] T& get(Entity e) {
    auto& s = storage<T>();
    if (!alive(e) || !s.contains(e)) throw_missing(e, s.name());
    return s.get(e);
  }
  template <class T>
  [[nodiscard]] const T& get(Entity e) const {
    const auto& s = storage<T>();
    if (!alive(e) || !s.contains(e)) throw_missing(e, s.name());
    return s.get(e);
  }
  template <class T>
  [[nodiscard]] T* try_get(Entity e) {
    return alive(e) ? storage<T>().try_get(e) : nullptr;
  }
  template <class T>
  [[nodiscard]] const T* try_get(Entity e) const {
    return alive(e) ? storage<T>().try_get(e) : nullptr;
  }

  template <class T>
  [[nodiscard]] Storage<T>& storage() {
    const std::uint32_t id = detail::type_id<T>();
    if (id >= storages_.size() || !storages_[id]) throw_unregistered(typeid(T).name());
    return static_cast<Storage<T>&>(*storages_[id]);
  }
  template <class T>
  [[nodiscard]] const Storage<T>& storage() const {
    return const_cast<World*>(this)->storage<T>();
  }

  // Views over one or more components: `const T` for read-only access. Iteration order is the
  // dense order of the smallest storage among the view's components (the first listed on a tie).
  template <class... Ts>
  View<Ts...> view();
  template <class... Ts>
  View<Ts...> view() const;

  // An owning group keeps the entities that have all of Ts packed at the front of each storage,
  // aligned index by index, so iteration is a plain loop over parallel arrays. A storage belongs to
  // at most one group. Create groups before adding components for the cheapest setup.
  template <class... Ts>
  Group<Ts...> group();

  // --- resources (singletons) ---------------------------------------------------------------
  // A state resource is hashed and snapshotted (the clock, the RNG); transient ones (asset
  // libraries, caches) are not.
  template <class T>
  T& set_resource(std::string name, T value, Persistence persistence = Persistence::transient) {
    const std::uint32_t id = detail::type_id<T>();
    if (resources_.size() <= id) resources_.resize(id + 1);
    if (resources_[id]) {
      auto& holder = static_cast<ResourceHolder<T>&>(*resources_[id]);
      holder.value = std::move(value);
      return holder.value;
    }
    if (persistence == Persistence::state) {
      if constexpr (!Reflected<T> && std::is_class_v<T>)
        throw std::logic_error("xf::World: state resource '" + name + "' has no field listing (xf_fields)");
      check_unique_name(name);
    }
    auto holder =
        std::make_unique<ResourceHolder<T>>(std::move(name), std::move(value), persistence == Persistence::state);
    auto* raw = holder.get();
    resources_[id] = std::move(holder);
    resource_order_.push_back(raw);
    return raw->value;
  }
  template <class T>
  [[nodiscard]] bool has_resource() const {
    const std::uint32_t id = detail::type_id<T>();
    return id < resources_.size() && resources_[id] != nullptr;
  }
  template <class T>
  [[nodiscard]] T& resource() {
    const std::uint32_t id = detail::type_id<T>();
    if (id >= resources_.size() || !resources_[id]) throw_missing_resource(typeid(T).name());
    return static_cast<ResourceHolder<T>&>(*resources_[id]).value;
  }
  template <class T>
  [[nodiscard]] const T& resource() const {
    return const_cast<World*>(this)->resource<T>();
  }
  template <class T>
  [[nodiscard]] T* try_resource() {
    return has_resource<T>() ? &resource<T>() : nullptr;
  }
  template <class T>
  [[nodiscard]] const T* try_resource() const {
    return has_resource<T>() ? &resource<T>() : nullptr;
  }

  // --- deferred structural changes ------------------------------------------------------------
  [[nodiscard]] CommandBuffer& commands() { return commands_; }
  void apply_commands() { commands_.apply(*this); }

  // --- state ----------------------------------------------------------------------------------
  // 64-bit hash of the simulation state: alive entities in slot order, every state component in
  // registration order and dense order (float bit patterns, field by field, never padding), every
  // state resource (tick count, RNG) in registration order.
  [[nodiscard]] std::uint64_t hash_state() const;
  // Whole-world snapshot to bytes, and restore into a world with the same registrations. restore()
  // is all or nothing: a buffer it refuses (SnapshotError: corrupt, truncated, another world's, or
  // naming components of entities that are not alive) leaves the world as it was; on success the
  // transient components are cleared and pending commands dropped.
  [[nodiscard]] std::vector<std::byte> snapshot() const;
  void restore(const std::vector<std::byte>& bytes);

  // Registered storages, in registration order (for tools and debug views).
  [[nodiscard]] const std::vector<StorageBase*>& storages() const { return storage_order_; }

 private:
  void restore_state(const std::vector<std::byte>& bytes);  // restore() without the rollback

  struct ResourceBase {
    ResourceBase(std::string n, bool p) : name(std::move(n)), persistent(p) {}
    virtual ~ResourceBase() = default;
    virtual void hash(Hasher64& h) const = 0;
    virtual void save(WriteArchive& ar) const = 0;
    virtual void load(ReadArchive& ar) = 0;
    std::string name;
    bool persistent;
  };
  template <class T>
  struct ResourceHolder final : ResourceBase {
    ResourceHolder(std::string n, T v, bool p) : ResourceBase(std::move(n), p), value(std::move(v)) {}
    void hash(Hasher64& h) const override {
      if constexpr (Reflected<T> || std::is_arithmetic_v<T>) hash_value(h, value);
    }
    void save(WriteArchive& ar) const override {
      if constexpr (Reflected<T> || std::is_arithmetic_v<T>) io(ar, value);
    }
    void load(ReadArchive& ar) override {
      if constexpr (Reflected<T> || std::is_arithmetic_v<T>) io(ar, value);
    }
    T value;
  };

  void require_alive(Entity e, const char* what) const;
  void check_unique_name(const std::string& name) const;
  [[noreturn]] static void throw_missing(Entity e, const std::string& component);
  [[noreturn]] static void throw_unregistered(const char* type);
  [[noreturn]] static void throw_missing_resource(const char* type);

  EntityRegistry entities_;
  std::vector<std::unique_ptr<StorageBase>> storages_;  // by type id
  std::vector<StorageBase*> storage_order_;             // by registration
  std::vector<std::unique_ptr<ResourceBase>> resources_;
  std::vector<ResourceBase*> resource_order_;
  std::vector<std::unique_ptr<GroupBase>> groups_;
  CommandBuffer commands_;
};

// ---------------------------------------------------------------------------------------------
template <class T>
template <class... Args>
T& Storage<T>::emplace(Entity e, Args&&... args) {
  T& value = push(e, T{std::forward<Args>(args)...});
  if (owner_group == nullptr) return value;
  owner_group->on_emplace(e);
  return values_[dense_index(e.index)];
}

template <class... Ts>
class View {
  static_assert(sizeof...(Ts) >= 1, "a view needs at least one component");
  template <class T>
  using storage_ptr =
      std::conditional_t<std::is_const_v<T>, const Storage<std::remove_const_t<T>>*, Storage<std::remove_const_t<T>>*>;

 public:
  explicit View(storage_ptr<Ts>... storages) : storages_(storages...) {
    const StorageBase* candidates[] = {storages...};
    driver_ = candidates[0];
    for (const StorageBase* c : candidates)
      if (c->size() < driver_->size()) driver_ = c;
  }

  // f(Entity, Ts&...) or f(Ts&...). Structural changes inside go through world.commands().
  template <class F>
  void each(F&& f) const {
    if constexpr (sizeof...(Ts) == 1) {
      // One component: walk the packed arrays directly.
      auto* s = std::get<0>(storages_);
      auto& values = s->values();
      const auto& ents = s->entities();
      const std::size_t n = values.size();
      for (std::size_t i = 0; i < n; ++i) {
        if constexpr (std::is_invocable_v<F, Entity, Ts&...>)
          f(ents[i], values[i]);
        else
          f(values[i]);
      }
    } else {
      const std::vector<Entity>& ents = driver_->entities();
      const std::size_t n = ents.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Entity e = ents[i];
        if (!(contains<Ts>(e) && ...)) continue;
        if constexpr (std::is_invocable_v<F, Entity, Ts&...>)
          f(e, fetch<Ts>(e)...);
        else
          f(fetch<Ts>(e)...);
      }
    }
  }

  // Range-for support: `for (auto [e, a, b] : world.view<A, const B>())`.
  class iterator {
   public:
    iterator(const View* view, std::size_t i) : view_(view), i_(i) { skip(); }
    std::tuple<Entity, Ts&...> operator*() const {
      const Entity e = view_->driver_->entities()[i_];
      return {e, view_->template fetch<Ts>(e)...};
    }
    iterator& operator++() {
      ++i_;
      skip();
      return *this;
    }
    bool operator==(const iterator& o) const { return i_ == o.i_; }

   private:
    void skip() {
      const auto& ents = view_->driver_->entities();
      while (i_ < ents.size() && !(view_->template contains<Ts>(ents[i_]) && ...)) ++i_;
    }
    const View* view_;
    std::size_t i_;
  };
  [[nodiscard]] iterator begin() const { return iterator(this, 0); }
  [[nodiscard]] iterator end() const { return iterator(this, driver_->entities().size()); }

  // Upper bound on the number of entities visited (the driving storage's size).
  [[nodiscard]] std::size_t size_hint() const { return driver_->size(); }

 private:
  template <class T>
  bool contains(Entity e) const {
    return std::get<storage_ptr<T>>(storages_)->contains(e);
  }
  template <class T>
  T& fetch(Entity e) const {
    auto* s = std::get<storage_ptr<T>>(storages_);
    return s->values()[s->dense_index(e.index)];
  }

  std::tuple<storage_ptr<Ts>...> storages_;
  const StorageBase* driver_ = nullptr;
};

template <class... Ts>
class Group {
 public:
  Group(GroupBase* base, Storage<Ts>*... storages) : base_(base), storages_(storages...) {}
  [[nodiscard]] std::size_t size() const { return base_->size(); }
  // f(Entity, Ts&...) or f(Ts&...): a loop over parallel packed arrays.
  template <class F>
  void each(F&& f) const {
    const std::size_t n = base_->size();
    const Entity* ents = std::get<0>(storages_)->entities().data();
    auto arrays = std::apply([](auto*... s) { return std::tuple{s->values().data()...}; }, storages_);
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (std::is_invocable_v<F, Entity, Ts&...>)
        std::apply([&](auto*... a) { f(ents[i], a[i]...); }, arrays);
      else
        std::apply([&](auto*... a) { f(a[i]...); }, arrays);
    }
  }

 private:
  GroupBase* base_;
  std::tuple<Storage<Ts>*...> storages_;
};

template <class... Ts>
View<Ts...> World::view() {
  return View<Ts...>(&storage<std::remove_const_t<Ts>>()...);
}

template <class... Ts>
View<Ts...> World::view() const {
  static_assert((std::is_const_v<Ts> && ...), "a view of a const World has read-only components: view<const T>()");
  return View<Ts...>(&storage<std::remove_const_t<Ts>>()...);
}

template <class... Ts>
Group<Ts...> World::group() {
  static_assert(sizeof...(Ts) >= 2, "a group owns at least two components");
  std::vector<StorageBase*> owned{&storage<Ts>()...};
  // Reuse an existing group over the same storages.
  for (auto& g : groups_)
    if (g->owned == owned) return Group<Ts...>(g.get(), &storage<Ts>()...);
  for (StorageBase* s : owned)
    if (s->owner_group != nullptr)
      throw std::logic_error("xf::World::group: storage '" + s->name() + "' already belongs to another group");
  auto base = std::make_unique<GroupBase>();
  base->owned = owned;
  for (StorageBase* s : owned) s->owner_group = base.get();
  // Pull in the entities that already have every component.
  for (Entity e : std::vector<Entity>(owned.front()->entities())) base->on_emplace(e);
  groups_.push_back(std::move(base));
  return Group<Ts...>(groups_.back().get(), &storage<Ts>()...);
}

// Command buffer templates that need the full World.
template <class T>
void CommandBuffer::add(Entity e, T value) {
  commands_.push_back([e, v = std::move(value)](World& w) mutable {
    if (w.alive(e))
      w.add<T>(e, std::move(v));
    else
      return false;
    return true;
  });
}
template <class T>
void CommandBuffer::remove(Entity e) {
  commands_.push_back([e](World& w) {
    if (!w.alive(e)) return false;
    w.remove<T>(e);
    return true;
  });
}

}  // namespace xf
