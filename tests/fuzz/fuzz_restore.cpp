// libFuzzer target: World::restore over arbitrary bytes, into a world with everything ExtremeFace
// installs (every component and state resource registered) and one character on a small quad face.
// A corrupt buffer must be refused with SnapshotError and leave no crash behind; a buffer it accepts
// must leave every component on an alive entity and snapshot and restore again to the same state
// hash; a refused one must leave the world as it was. With XF_FUZZ_WRITE_SEED=<file> in the
// environment the harness first writes its own world's snapshot there (a seed that always matches
// this build's layout: scripts/fuzz.sh uses it).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include <components/emotion.hpp>
#include <xf/assets/loader.hpp>
#include <xf/ecs/world.hpp>
#include <xf/plugin/extreme_face.hpp>

namespace {

// A two-triangle quad with a jawOpen target, its buffer a data: URI.
constexpr std::string_view quad_gltf =
    R"json({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],"meshes":[{"n)json"
    R"json(ame":"quad","extras":{"targetNames":["jawOpen"]},"primitives":[{"attributes":{"POSITION":0,"NORM)json"
    R"json(AL":1},"indices":2,"targets":[{"POSITION":3}]}]}],"accessors":[{"bufferView":0,"componentType":5)json"
    R"json(126,"count":4,"type":"VEC3"},{"bufferView":1,"componentType":5126,"count":4,"type":"VEC3"},{"buf)json"
    R"json(ferView":2,"componentType":5123,"count":6,"type":"SCALAR"},{"bufferView":3,"componentType":5126,)json"
    R"json("count":4,"type":"VEC3"}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0)json"
    R"json(,"byteOffset":48,"byteLength":48},{"buffer":0,"byteOffset":96,"byteLength":12},{"buffer":0,"byte)json"
    R"json(Offset":108,"byteLength":48}],"buffers":[{"byteLength":156,"uri":"data:application/octet-stream;)json"
    R"json(base64,AAAAAAAAAAAAAAAAzczMPQAAAAAAAAAAzczMPQAAgD4AAAAAAAAAAAAAgD4AAAAAAAAAAAAAAAAAAIA/AAAAAAAAA)json"
    R"json(AAAAIA/AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAABAAIAAAACAAMAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAArXI)json"
    R"json(zwAAAAAAAAAAArXIzwAAAAA"}]})json";

void require(bool ok) {
  if (!ok) __builtin_trap();
}

struct Scene {
  xf::World world;
  xf::Schedule schedule;
  Scene() {
    xf::install_extreme_face(world, schedule, {.seed = 7, .threads = 1});
    const auto* p = reinterpret_cast<const std::uint8_t*>(quad_gltf.data());
    const xf::LoadResult r = xf::load_face_from_memory(std::span<const std::uint8_t>(p, quad_gltf.size()));
    require(r.face != nullptr);
    const xf::Entity npc = xf::spawn_character(world, xf::add_face_mesh(world, r.face));
    world.get<xf::Emotion>(npc)[xf::EmotionKind::fear] = 0.9f;
    world.get<xf::Emotion>(npc)[xf::EmotionKind::sadness] = 0.8f;
    for (int i = 0; i < 30; ++i) xf::run_frame(world, schedule, 16'666'667);
  }
};

Scene& scene() {
  static Scene* s = new Scene();  // never destroyed: libFuzzer exits without running destructors
  return *s;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  Scene& s = scene();
  if (const char* seed = std::getenv("XF_FUZZ_WRITE_SEED")) {
    const std::vector<std::byte> bytes = s.world.snapshot();
    std::ofstream(seed, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  return 0;
}

namespace {

// Every component of every storage belongs to an alive entity that the storage finds again.
void require_consistent(const xf::World& world) {
  for (const xf::StorageBase* s : world.storages())
    for (const xf::Entity e : s->entities()) {
      require(world.alive(e));
      require(s->contains(e));
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  xf::World& world = scene().world;
  const std::uint64_t before = world.hash_state();
  const std::vector<std::byte> bytes(reinterpret_cast<const std::byte*>(data),
                                     reinterpret_cast<const std::byte*>(data) + size);
  try {
    world.restore(bytes);
  } catch (const xf::SnapshotError&) {
    require(world.hash_state() == before);  // refused: all or nothing, the world is as it was
    require_consistent(world);
    return 0;
  }
  require_consistent(world);
  const std::uint64_t hash = world.hash_state();
  world.restore(world.snapshot());
  require(world.hash_state() == hash);
  return 0;
}
