// Surface topology for particles walking over the face: neighbours across every edge, computed on
// welded vertices so exporters' UV-seam splits do not look like holes.
#include <algorithm>
#include <bit>
#include <cstring>
#include <numeric>

#include "build.hpp"

namespace xf::detail {
namespace {

std::uint32_t float_key(float f) {
  if (f == 0.0f) f = 0.0f;  // -0 and +0 are one position
  return std::bit_cast<std::uint32_t>(f);
}

}  // namespace

void build_topology(FaceMesh& mesh, const std::vector<std::int64_t>& original_index) {
  const std::size_t nv = mesh.rest_positions.size();
  FaceTopology& topo = mesh.topology;

  // Material class of each vertex, from its primitive.
  std::vector<std::uint8_t> vclass(nv, static_cast<std::uint8_t>(MaterialClass::other));
  for (const FacePrimitive& p : mesh.primitives)
    for (std::uint32_t v = p.first_vertex; v < p.first_vertex + p.vertex_count && v < nv; ++v)
      vclass[v] = static_cast<std::uint8_t>(p.material);

  // Weld: sort vertices by (class, key) and give each group its smallest vertex index.
  struct Key {
    std::uint8_t cls;
    std::array<std::uint32_t, 3> k;
    std::uint32_t v;
  };
  std::vector<Key> keys(nv);
  const bool by_index = original_index.size() == nv;
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (by_index && original_index[v] >= 0) {
      const auto oi = static_cast<std::uint64_t>(original_index[v]);
      keys[v] = Key{vclass[v], {0xffffffffu, static_cast<std::uint32_t>(oi >> 32), static_cast<std::uint32_t>(oi)}, v};
    } else {
      const glm::vec3& p = mesh.rest_positions[v];
      keys[v] = Key{vclass[v], {float_key(p.x), float_key(p.y), float_key(p.z)}, v};
    }
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.cls != b.cls) return a.cls < b.cls;
    if (a.k != b.k) return a.k < b.k;
    return a.v < b.v;
  });
  topo.weld.assign(nv, 0);
  for (std::size_t i = 0; i < nv;) {
    std::size_t j = i;
    while (j < nv && keys[j].cls == keys[i].cls && keys[j].k == keys[i].k) ++j;
    for (std::size_t k = i; k < j; ++k) topo.weld[keys[k].v] = keys[i].v;  // keys[i].v is the smallest
    i = j;
  }

  // Edges on welded vertices: (min, max, triangle, edge slot), sorted so twins sit together.
  const std::size_t nt = mesh.triangles.size();
  struct Edge {
    std::uint32_t a, b, tri;
    std::uint8_t slot;
  };
  std::vector<Edge> edges;
  edges.reserve(nt * 3);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    for (std::uint8_t e = 0; e < 3; ++e) {
      std::uint32_t a = topo.weld[tri[e]], b = topo.weld[tri[(e + 1) % 3]];
      if (a == b) continue;  // degenerate edge: no neighbour across it
      if (a > b) std::swap(a, b);
      edges.push_back(Edge{a, b, t, e});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    if (x.a != y.a) return x.a < y.a;
    if (x.b != y.b) return x.b < y.b;
    return x.tri < y.tri;
  });
  topo.triangle_neighbours.assign(nt, {no_neighbour, no_neighbour, no_neighbour});
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    // Manifold edge: two triangles see each other. Non-manifold (3+): pair them in index order,
    // so each still gets one stable neighbour.
    for (std::size_t k = i; k + 1 < j; k += 2) {
      topo.triangle_neighbours[edges[k].tri][edges[k].slot] = edges[k + 1].tri;
      topo.triangle_neighbours[edges[k + 1].tri][edges[k + 1].slot] = edges[k].tri;
    }
    i = j;
  }

  // Representative -> triangles CSR: each welded group's triangles listed once, under its
  // representative (other members read it through weld[]; FaceTopology::triangles_around). Linear
  // in the triangles (at most three entries each) however large a group is: a copy per member made
  // a group of n vertices cost n^2 (a degenerate strip of 65,538 vertices at one point wrapped the
  // 32-bit offsets).
  static_assert(3 * limits::max_face_triangles <= 0xffffffffull, "32-bit offsets hold three entries per triangle");
  std::vector<std::uint32_t> rep_count(nv, 0);
  for (const auto& tri : mesh.triangles) {
    const std::uint32_t a = topo.weld[tri[0]], b = topo.weld[tri[1]], c = topo.weld[tri[2]];
    ++rep_count[a];
    if (b != a) ++rep_count[b];
    if (c != a && c != b) ++rep_count[c];
  }
  topo.vertex_triangle_offsets.assign(nv + 1, 0);
  for (std::size_t v = 0; v < nv; ++v)
    topo.vertex_triangle_offsets[v + 1] = topo.vertex_triangle_offsets[v] + rep_count[v];
  topo.vertex_triangles.resize(topo.vertex_triangle_offsets[nv]);
  std::vector<std::uint32_t> fill(topo.vertex_triangle_offsets.begin(), topo.vertex_triangle_offsets.end() - 1);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const std::uint32_t a = topo.weld[tri[0]], b = topo.weld[tri[1]], c = topo.weld[tri[2]];
    topo.vertex_triangles[fill[a]++] = t;
    if (b != a) topo.vertex_triangles[fill[b]++] = t;
    if (c != a && c != b) topo.vertex_triangles[fill[c]++] = t;
  }
}

}  // namespace xf::detail
