// libFuzzer target: xf::load_face_from_memory over arbitrary bytes. Whatever the bytes, the loader
// returns a face or an error with a code, never crashes (ASan/UBSan abort on any memory error or
// undefined behaviour), stays inside its memory cap, and a face it returns is sound: finite
// positions, triangle corners and weld entries inside the vertex count, a vertex->triangle table
// that names real triangles.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <xf/assets/loader.hpp>

namespace {

void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const xf::LoadResult r = xf::load_face_from_memory(std::span<const std::uint8_t>(data, size));
  require(r.memory_bytes <= xf::limits::max_load_bytes);
  if (!r.face) {
    require(r.error.has_value() && !r.error->code.empty() && !r.error->message.empty());
    return 0;
  }
  const xf::FaceMesh& f = *r.face;
  const std::size_t nv = f.rest_positions.size();
  for (const glm::vec3& p : f.rest_positions) require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  for (const glm::vec3& n : f.rest_normals) require(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
  for (const auto& t : f.triangles)
    for (std::uint32_t v : t) require(v < nv);
  require(f.topology.weld.size() == nv);
  for (std::uint32_t w : f.topology.weld) require(w < nv);
  require(f.topology.vertex_triangles.size() <= 3 * f.triangles.size());
  for (std::uint32_t v = 0; v < nv; ++v)
    for (std::uint32_t t : f.topology.triangles_around(v)) require(t < f.triangles.size());
  for (const xf::MorphTarget& m : f.morph_targets) {
    for (std::uint32_t v : m.vertices) require(v < nv);
    for (const glm::vec3& d : m.position_deltas)
      require(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z));
  }
  return 0;
}
