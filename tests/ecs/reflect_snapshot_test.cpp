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
