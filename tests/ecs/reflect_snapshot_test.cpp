#include <gtest/gtest.h>

#include <cstring>

#include "xf/ecs/clock.hpp"
#include "xf/ecs/world.hpp"
#include "xf/math/rng.hpp"

namespace {
// Has padding between `flag` and `value`: the hash must read fields, never bytes of the struct.
struct Padded {
  std::uint8_t flag = 0;
  double value = 0;
};
constexpr auto xf_fields(const Padded*) { return std::tuple{&Padded::flag, &Padded::value}; }

struct Inner {
  glm::vec3 p{0.0f};
  std::vector<float> samples;
};
constexpr auto xf_fields(const Inner*) { return std::tuple{&Inner::p, &Inner::samples}; }

struct Outer {
  std::string name;
  std::array<Inner, 2> parts;
  std::vector<Inner> more;
  xf::Entity target;
  bool on = false;
  glm::mat4 m{1.0f};
};
constexpr auto xf_fields(const Outer*) {
  return std::tuple{&Outer::name, &Outer::parts, &Outer::more, &Outer::target, &Outer::on, &Outer::m};
}

std::uint64_t hash_of(const Padded& p) {
  xf::Hasher64 h;
  xf::hash_value(h, p);
  return h.finish();
}
}  // namespace

TEST(Reflect, HashIgnoresStructPadding) {
  alignas(Padded) unsigned char a_bytes[sizeof(Padded)];
  alignas(Padded) unsigned char b_bytes[sizeof(Padded)];
  std::memset(a_bytes, 0x00, sizeof a_bytes);
  std::memset(b_bytes, 0xAB, sizeof b_bytes);
  auto* a = new (a_bytes) Padded;
  auto* b = new (b_bytes) Padded;
  a->flag = b->flag = 3;
  a->value = b->value = 1.5;
  EXPECT_EQ(hash_of(*a), hash_of(*b));
  b->value = 1.5000001;
  EXPECT_NE(hash_of(*a), hash_of(*b));
}

TEST(Reflect, FloatsHashByBitPattern) {
  Padded pos{1, 0.0}, neg{1, -0.0};
  EXPECT_NE(hash_of(pos), hash_of(neg)) << "bit patterns, so -0 and +0 differ (state must match exactly)";
}

TEST(Snapshot, RoundTripsNestedComponentsAndResources) {
  auto setup = [](xf::World& w) {
    xf::install_core(w, 77);
    w.register_component<Outer>("Outer");
    w.register_component<Padded>("Padded");
  };
  xf::World a;
  setup(a);
  for (int i = 0; i < 20; ++i) {
    const auto e = a.create();
    Outer o;
    o.name = "npc" + std::to_string(i);
    o.parts[1].samples = {1.0f, 2.0f, float(i)};
    o.more.resize(static_cast<std::size_t>(i % 3));
    o.target = e;
    o.on = (i % 2) != 0;
    a.add<Outer>(e, o);
    if (i % 4 == 0) a.add<Padded>(e, Padded{1, i * 0.25});
  }
  a.destroy(xf::Entity{5, 0});
  a.resource<xf::Pcg32>().next_u32();
  const auto bytes = a.snapshot();

  xf::World b;
  setup(b);
  b.restore(bytes);
  EXPECT_EQ(a.hash_state(), b.hash_state());
  EXPECT_EQ(b.get<Outer>(xf::Entity{7, 0}).name, "npc7");
  EXPECT_FALSE(b.alive(xf::Entity{5, 0}));
  EXPECT_EQ(b.create().index, 5u) << "free list restored: the same ids come next";
  EXPECT_EQ(a.resource<xf::Pcg32>().next_u32(), b.resource<xf::Pcg32>().next_u32());
}

TEST(Snapshot, CorruptOrMismatchedBuffersAreRefusedWithoutDamage) {
  xf::World a;
  xf::install_core(a, 1);
  a.register_component<Padded>("Padded");
  a.add<Padded>(a.create(), Padded{2, 3.0});
  const auto bytes = a.snapshot();
  const auto before = a.hash_state();

  auto truncated = bytes;
  truncated.resize(truncated.size() / 2);
  xf::World b;
  xf::install_core(b, 1);
  b.register_component<Padded>("Padded");
  EXPECT_THROW(b.restore(truncated), xf::SnapshotError);

  std::vector<std::byte> garbage(64, std::byte{0xff});
  EXPECT_THROW(b.restore(garbage), xf::SnapshotError);

  // A huge element count in the buffer must not become a huge allocation.
  auto hostile = bytes;
  std::uint64_t huge = 0xffffffffffffULL;
  std::memcpy(hostile.data() + 8, &huge, sizeof huge);
  EXPECT_THROW(b.restore(hostile), xf::SnapshotError);

  xf::World other;
  xf::install_core(other, 1);
  other.register_component<Outer>("Outer");
  EXPECT_THROW(other.restore(bytes), xf::SnapshotError);
  EXPECT_EQ(a.hash_state(), before);
}

TEST(Snapshot, TransientComponentsAreNotState) {
  struct Cache {
    int scratch = 0;
  };
  xf::World a;
  xf::install_core(a, 1);
  a.register_component<Cache>("Cache", xf::Persistence::transient);
  const auto h0 = a.hash_state();
  a.add<Cache>(a.create(), Cache{5});
  const auto h1 = a.hash_state();
  EXPECT_NE(h0, h1) << "the new entity counts";
  a.get<Cache>(xf::Entity{0, 0}).scratch = 9;
  EXPECT_EQ(a.hash_state(), h1) << "transient data is not hashed";
  EXPECT_THROW(a.register_component<Padded>("Cache"), std::logic_error);
}

TEST(Snapshot, UnlistedStateComponentIsRejected) {
  struct NoFields {
    int x = 0;
  };
  xf::World w;
  EXPECT_THROW(w.register_component<NoFields>("NoFields"), std::logic_error);
}

// World::restore is all or nothing, and accepts only a registry and storages the world could have
// made (found by fuzzing restore: a buffer refused part-way left the storages it had loaded, a
// component could name an entity that was not alive or name one twice, and an entity index of
// 2^32 - 1 grew a storage's sparse array to 8 MB for good).
namespace {

// Offset of the first entity index of storage `name` in a snapshot: after the name (u64 length +
// characters) comes the entity count (u64), then each entity (index u32, generation u32).
std::size_t first_entity_at(const std::vector<std::byte>& bytes, const std::string& name) {
  for (std::size_t i = 0; i + name.size() <= bytes.size(); ++i)
    if (std::memcmp(bytes.data() + i, name.data(), name.size()) == 0) return i + name.size() + 8;
  return 0;
}

struct TwoWorlds {
  xf::World a, b;
  xf::Entity a0, a1;
  TwoWorlds() {
    for (xf::World* w : {&a, &b}) {
      xf::install_core(*w, 1);
      w->register_component<Padded>("Padded");
    }
    a0 = a.create();
    a1 = a.create();
    a.add<Padded>(a0, Padded{1, 1.0});
    a.add<Padded>(a1, Padded{2, 2.0});
    const xf::Entity b0 = b.create();
    b.add<Padded>(b0, Padded{7, 7.0});
  }
  // b refuses `bytes` and is exactly as it was.
  void expect_refused_without_damage(const std::vector<std::byte>& bytes) {
    const std::uint64_t before = b.hash_state();
    const std::vector<std::byte> state = b.snapshot();
    EXPECT_THROW(b.restore(bytes), xf::SnapshotError);
    EXPECT_EQ(b.hash_state(), before);
    EXPECT_EQ(b.snapshot(), state);
    EXPECT_EQ(b.storage<Padded>().size(), 1u);
    EXPECT_EQ(b.storage<Padded>().values()[0].flag, 7);
  }
};

}  // namespace

TEST(Snapshot, ARefusedBufferLeavesTheWorldAsItWas) {
  TwoWorlds w;
  const auto bytes = w.a.snapshot();
  // Cut at every length: the storages load before the resources, so most cuts fail after the
  // components were read.
  for (std::size_t n = 0; n < bytes.size(); ++n)
    w.expect_refused_without_damage(
        std::vector<std::byte>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n)));
  auto longer = bytes;
  longer.push_back(std::byte{0});
  w.expect_refused_without_damage(longer);
  w.b.restore(bytes);
  EXPECT_EQ(w.b.hash_state(), w.a.hash_state());
}

TEST(Snapshot, ComponentsOfDeadRepeatedOrMissingEntitiesAreRefused) {
  TwoWorlds w;
  w.a.destroy(w.a1);                              // slot 1 is dead (and on the free list)
  w.a.add<Padded>(w.a.create(), Padded{3, 3.0});  // reuses slot 1, generation 1
  const auto bytes = w.a.snapshot();
  const std::size_t at = first_entity_at(bytes, "Padded");
  ASSERT_GT(at, 0u);
  auto put = [&](std::size_t offset, std::uint32_t v) {
    auto out = bytes;
    std::memcpy(out.data() + offset, &v, 4);
    return out;
  };
  w.expect_refused_without_damage(put(at + 8 + 4, 0));        // second component: slot 1 at generation 0 (dead)
  w.expect_refused_without_damage(put(at + 8, 0));            // second component: slot 0 again (repeated)
  w.expect_refused_without_damage(put(at + 8, 0xffffffffu));  // a slot the registry does not have
  w.expect_refused_without_damage(put(at, 5));                // a slot past the registry
  EXPECT_EQ(w.b.storage<Padded>().dense_index(0xffffffffu), xf::StorageBase::absent);
  w.b.restore(bytes);
  EXPECT_EQ(w.b.hash_state(), w.a.hash_state());
}

TEST(Snapshot, AnInconsistentEntityRegistryIsRefused) {
  TwoWorlds w;
  w.a.destroy(w.a1);
  const auto bytes = w.a.snapshot();
  // Layout: magic (8) | generations (u64 n=2, 2 x u32) | alive flags (u64 n=2, 2 x u8) |
  // free list (u64 n=1, u32) | alive count (u64).
  const std::size_t flags = 8 + 8 + 8, free_list = flags + 8 + 2, alive = free_list + 8 + 4;
  auto set8 = [&](std::size_t offset, std::uint8_t v) {
    auto out = bytes;
    std::memcpy(out.data() + offset, &v, 1);
    return out;
  };
  auto set32 = [&](std::size_t offset, std::uint32_t v) {
    auto out = bytes;
    std::memcpy(out.data() + offset, &v, 4);
    return out;
  };
  ASSERT_EQ(std::to_integer<int>(bytes[flags + 8]), 1);
  ASSERT_EQ(std::to_integer<int>(bytes[flags + 9]), 0);
  w.expect_refused_without_damage(set8(flags + 8, 2));       // an alive flag of 2
  w.expect_refused_without_damage(set8(flags + 9, 1));       // the count says 1 alive, the flags 2
  w.expect_refused_without_damage(set32(free_list + 8, 0));  // the free list hands out alive slot 0
  w.expect_refused_without_damage(set32(free_list + 8, 9));  // a slot past the registry
  w.expect_refused_without_damage(set32(alive, 2));
  w.b.restore(bytes);
  EXPECT_EQ(w.b.hash_state(), w.a.hash_state());
}
