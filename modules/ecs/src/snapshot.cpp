// Snapshot format (little-endian, this build's layout; not a cross-version save format):
//   "XFSNAP01" | entity registry (generations, alive bits, free list) |
//   per state storage, in registration order: name, entities, values |
//   per state resource, in registration order: name, value | per group: size.
// restore() requires a world with the same registrations (checked by name) and replaces its state.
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
    throw SnapshotError(std::string("xf snapshot: expected ") + kind + " '" + expected + "' but the buffer has '" + got +
                        "' (the world's registrations differ from the snapshot's)");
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

void World::restore(const std::vector<std::byte>& bytes) {
  ReadArchive ar(bytes.data(), bytes.size());
  char head[8];
  ar.raw(head, sizeof head);
  if (std::memcmp(head, magic, sizeof magic) != 0) throw SnapshotError("xf snapshot: not a snapshot (bad magic)");
  // Read into temporaries first so a corrupt buffer leaves the registry untouched.
  EntityRegistry loaded;
  io(ar, loaded.generations_);
  io(ar, loaded.alive_bits_);
  io(ar, loaded.free_list_);
  std::uint64_t alive = 0;
  io(ar, alive);
  if (loaded.alive_bits_.size() != loaded.generations_.size())
    throw SnapshotError("xf snapshot: entity registry is inconsistent");
  loaded.alive_count_ = static_cast<std::size_t>(alive);
  for (StorageBase* s : storage_order_)
    if (s->persistent()) {
      expect_name(ar, s->name(), "component");
      s->load(ar);
    } else {
      s->clear();
    }
  for (ResourceBase* r : resource_order_)
    if (r->persistent) {
      expect_name(ar, r->name, "resource");
      r->load(ar);
    }
  for (auto& g : groups_) {
    std::uint64_t size = 0;
    io(ar, size);
    g->size_ = static_cast<std::size_t>(size);
  }
  entities_ = std::move(loaded);
  commands_.discard();
}

}  // namespace xf
