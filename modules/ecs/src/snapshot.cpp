// Snapshot format (little-endian, this build's layout; not a cross-version save format):
//   "XFSNAP01" | entity registry (generations, alive bits, free list) |
//   per state storage, in registration order: name, entities, values |
//   per state resource, in registration order: name, value | per group: size.
// restore() requires a world with the same registrations (checked by name) and replaces its state,
// all or nothing: the registry, every component's entities (alive, once each) and the groups are
// checked, and a refused buffer leaves the world as it was.
#include <cstring>
#include <string>

#include "xf/ecs/world.hpp"

namespace xf {

namespace {
constexpr char magic[8] = {'X', 'F', 'S', 'N', 'A', 'P', '0', '1'};

void expect_name(ReadArchive& ar, const std::string& expected, const char* kind) {
  std::string got;
  io(ar, got);
  if (got != expected)
    throw SnapshotError(std::string("xf snapshot: expected ") + kind + " '" + expected + "' but the buffer has '" +
                        got + "' (the world's registrations differ from the snapshot's)");
}
}  // namespace

std::vector<std::byte> World::snapshot() const {
  std::vector<std::byte> out;
  WriteArchive ar(out);
  ar.raw(magic, sizeof magic);
  io(ar, entities_.generations_);
  io(ar, entities_.alive_bits_);
  io(ar, entities_.free_list_);
  std::uint64_t alive = entities_.alive_count_;
  io(ar, alive);
  for (const StorageBase* s : storage_order_)
    if (s->persistent()) {
      io(ar, s->name());
      s->save(ar);
    }
  for (const ResourceBase* r : resource_order_)
    if (r->persistent) {
      io(ar, r->name);
      r->save(ar);
    }
  for (const auto& g : groups_) {
    std::uint64_t size = g->size_;
    io(ar, size);
  }
  return out;
}

namespace {

// The registry as read from a buffer must be one the world could have made: one alive flag (0/1)
// per slot, the alive count matching, a free list of distinct dead slots (create() hands them out).
void check_registry(const EntityRegistry& r, std::uint64_t alive) {
  if (r.alive_bits_.size() != r.generations_.size())
    throw SnapshotError("xf snapshot: entity registry is inconsistent");
  std::uint64_t count = 0;
  for (const std::uint8_t bit : r.alive_bits_) {
    if (bit > 1) throw SnapshotError("xf snapshot: entity registry has an alive flag other than 0 or 1");
    count += bit;
  }
  if (count != alive)
    throw SnapshotError("xf snapshot: entity registry says " + std::to_string(alive) + " alive entities but flags " +
                        std::to_string(count));
  std::vector<bool> listed(r.generations_.size(), false);
  for (const std::uint32_t i : r.free_list_) {
    if (i >= r.generations_.size() || r.alive_bits_[i] != 0 || listed[i])
      throw SnapshotError("xf snapshot: entity free list names slot " + std::to_string(i) +
                          ", which is past the registry, alive or listed twice");
    listed[i] = true;
  }
}

}  // namespace

void World::restore(const std::vector<std::byte>& bytes) {
  // All or nothing: the state is saved first and put back when the buffer is refused part-way, so
  // a corrupt buffer (SnapshotError) leaves the world as it was.
  const std::vector<std::byte> previous = snapshot();
  try {
    restore_state(bytes);
  } catch (...) {
    restore_state(previous);
    throw;
  }
  for (StorageBase* s : storage_order_)
    if (!s->persistent()) s->clear();
  commands_.discard();
}

void World::restore_state(const std::vector<std::byte>& bytes) {
  ReadArchive ar(bytes.data(), bytes.size());
  char head[8];
  ar.raw(head, sizeof head);
  if (std::memcmp(head, magic, sizeof magic) != 0) throw SnapshotError("xf snapshot: not a snapshot (bad magic)");
  EntityRegistry loaded;
  io(ar, loaded.generations_);
  io(ar, loaded.alive_bits_);
  io(ar, loaded.free_list_);
  std::uint64_t alive = 0;
  io(ar, alive);
  check_registry(loaded, alive);
  loaded.alive_count_ = static_cast<std::size_t>(alive);
  for (StorageBase* s : storage_order_)
    if (s->persistent()) {
      expect_name(ar, s->name(), "component");
      s->load(ar, loaded);
    }
  for (ResourceBase* r : resource_order_)
    if (r->persistent) {
      expect_name(ar, r->name, "resource");
      r->load(ar);
    }
  for (auto& g : groups_) {
    std::uint64_t size = 0;
    io(ar, size);
    // An owning group keeps its members at the front of every storage it owns, in one order.
    for (const StorageBase* s : g->owned) {
      if (size > s->size())
        throw SnapshotError("xf snapshot: a group is larger than the storage '" + s->name() + "' it owns");
      for (std::uint64_t i = 0; i < size; ++i)
        if (s->entities()[i] != g->owned.front()->entities()[i])
          throw SnapshotError("xf snapshot: the members of a group are not at the front of '" + s->name() + "'");
    }
    g->size_ = static_cast<std::size_t>(size);
  }
  if (ar.remaining() != 0)
    throw SnapshotError("xf snapshot: " + std::to_string(ar.remaining()) + " bytes after the end of the snapshot");
  entities_ = std::move(loaded);
}

}  // namespace xf
