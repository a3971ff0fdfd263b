#pragma once
// Sparse-set component storage: a paged sparse array maps an entity's slot index to a position in
// two densely packed arrays (entities and components), so iteration walks contiguous memory.
//
// Iteration order (documented, and a function of the sequence of operations only): components are
// appended at the end of the dense arrays; removing one moves the last element into its place
// (swap-and-pop). An owning group (see world.hpp) additionally keeps the entities that have all of
// its components at the front, in the order they joined the group.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "xf/ecs/entity.hpp"
#include "xf/ecs/reflect.hpp"

namespace xf {

class World;
class GroupBase;

class StorageBase {
 public:
  static constexpr std::uint32_t page_bits = 12;
  static constexpr std::uint32_t page_size = 1u << page_bits;
  static constexpr std::uint32_t absent = 0xffffffffu;

  explicit StorageBase(std::string name, bool persistent) : name_(std::move(name)), persistent_(persistent) {}
  StorageBase(const StorageBase&) = delete;
  StorageBase& operator=(const StorageBase&) = delete;
  virtual ~StorageBase() = default;

  [[nodiscard]] bool contains(Entity e) const {
    const std::uint32_t pos = dense_index(e.index);
    return pos != absent && entities_[pos] == e;
  }
  [[nodiscard]] std::uint32_t dense_index(std::uint32_t entity_index) const {
    const std::uint32_t page = entity_index >> page_bits;
    if (page >= sparse_.size() || !sparse_[page]) return absent;
    return (*sparse_[page])[entity_index & (page_size - 1)];
  }
  [[nodiscard]] std::size_t size() const { return entities_.size(); }
  [[nodiscard]] const std::vector<Entity>& entities() const { return entities_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] bool persistent() const { return persistent_; }

  // Removes e's component if present; returns whether it was.
  bool remove(Entity e);
  virtual void clear() = 0;
  virtual void reserve(std::size_t n) = 0;

  // State hashing and snapshots, in dense order.
  virtual void hash(Hasher64& h) const = 0;
  virtual void save(WriteArchive& ar) const = 0;
  // Replaces the contents with what `ar` holds, all or nothing: every entity must be alive in
  // `registry` (the one being restored) and appear once, else SnapshotError and nothing changes.
  virtual void load(ReadArchive& ar, const EntityRegistry& registry) = 0;

  // Swap two dense positions: owning groups keep their members packed at the front with it, and a
  // system may lay out a storage no group owns (owner_group == nullptr) in an order of its own.
  void swap_dense(std::uint32_t a, std::uint32_t b);

  GroupBase* owner_group = nullptr;

 protected:
  void set_sparse(std::uint32_t entity_index, std::uint32_t pos);
  // Throws SnapshotError unless every entity is alive in `registry` and none repeats.
  void check_loaded_entities(const std::vector<Entity>& loaded, const EntityRegistry& registry) const;
  virtual void swap_values(std::uint32_t a, std::uint32_t b) = 0;
  virtual void pop_value_into(std::uint32_t pos) = 0;  // move last value to pos, then pop

  std::string name_;
  bool persistent_;
  std::vector<std::unique_ptr<std::array<std::uint32_t, page_size>>> sparse_;
  std::vector<Entity> entities_;
};

template <class T>
class Storage final : public StorageBase {
 public:
  using StorageBase::StorageBase;

  template <class... Args>
  T& emplace(Entity e, Args&&... args);  // defined in world.hpp (needs the group hook)

  [[nodiscard]] T& get(Entity e) { return values_[dense_index(e.index)]; }
  [[nodiscard]] const T& get(Entity e) const { return values_[dense_index(e.index)]; }
  [[nodiscard]] T* try_get(Entity e) { return contains(e) ? &values_[dense_index(e.index)] : nullptr; }
  [[nodiscard]] const T* try_get(Entity e) const { return contains(e) ? &values_[dense_index(e.index)] : nullptr; }

  [[nodiscard]] std::vector<T>& values() { return values_; }
  [[nodiscard]] const std::vector<T>& values() const { return values_; }

  void clear() override {
    for (auto& page : sparse_)
      if (page) page->fill(absent);
    entities_.clear();
    values_.clear();
  }
  void reserve(std::size_t n) override {
    entities_.reserve(n);
    values_.reserve(n);
    const std::size_t pages = (n + page_size - 1) / page_size;
    if (sparse_.size() < pages) sparse_.resize(pages);
    for (auto& page : sparse_)
      if (!page) {
        page = std::make_unique<std::array<std::uint32_t, page_size>>();
        page->fill(absent);
      }
  }

  void hash(Hasher64& h) const override {
    if constexpr (Reflected<T>) {
      HashArchive ar(h);
      h.string(name_);
      h.u64(entities_.size());
      for (std::size_t i = 0; i < entities_.size(); ++i) {
        io(ar, entities_[i]);
        io(ar, values_[i]);
      }
    }
  }
  void save(WriteArchive& ar) const override {
    if constexpr (Reflected<T>) {
      io(ar, entities_);
      for (const T& v : values_) io(ar, v);
    }
  }
  void load(ReadArchive& ar, const EntityRegistry& registry) override {
    if constexpr (Reflected<T>) {
      // Read and checked in full before anything is replaced.
      std::vector<Entity> loaded;
      io(ar, loaded);
      ar.check_count(loaded.size(), 0);
      std::vector<T> values(loaded.size());
      for (auto& v : values) io(ar, v);
      check_loaded_entities(loaded, registry);
      clear();
      values_ = std::move(values);
      for (std::uint32_t i = 0; i < loaded.size(); ++i) set_sparse(loaded[i].index, i);
      entities_ = std::move(loaded);
    }
  }

 private:
  friend class World;
  void swap_values(std::uint32_t a, std::uint32_t b) override { std::swap(values_[a], values_[b]); }
  void pop_value_into(std::uint32_t pos) override {
    if (pos + 1 != values_.size()) values_[pos] = std::move(values_.back());
    values_.pop_back();
  }
  T& push(Entity e, T&& value) {
    set_sparse(e.index, static_cast<std::uint32_t>(entities_.size()));
    entities_.push_back(e);
    values_.push_back(std::move(value));
    return values_.back();
  }

  std::vector<T> values_;
};

}  // namespace xf
