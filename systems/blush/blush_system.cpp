#include "systems/blush/blush_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>

#include <components/sanitize.hpp>
#include <xf/ecs/clock.hpp>

namespace xf {

const SkinTableResource& default_skin_table() {
  static const SkinTableResource shared = [] {
    SkinTableResource r;
    auto model = std::make_shared<const skin::SkinModel>();
    r.table = std::make_shared<const skin::SkinTable>(skin::SkinTable::build(*model));
    r.model = std::move(model);
    return r;
  }();
  return shared;
}

namespace {

struct Graph {
  std::vector<std::uint32_t> rep;      // vertex → welded representative (or none)
  std::vector<std::uint32_t> offsets;  // CSR over representatives
  std::vector<std::uint32_t> neighbour;
  std::vector<float> length;
};

constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

Graph skin_graph(const FaceMesh& mesh) {
  const std::size_t n = mesh.rest_positions.size();
  const bool has_skin = std::find(mesh.triangle_materials.begin(), mesh.triangle_materials.end(), MaterialClass::skin) !=
                        mesh.triangle_materials.end();
  const auto is_skin = [&](std::size_t t) {
    return !has_skin || (t < mesh.triangle_materials.size() && mesh.triangle_materials[t] == MaterialClass::skin);
  };
  const auto weld = [&](std::uint32_t v) { return mesh.topology.weld.size() == n ? mesh.topology.weld[v] : v; };
  Graph g;
  g.rep.assign(n, none);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(mesh.triangles.size() * 6);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!is_skin(t)) continue;
    const auto& tri = mesh.triangles[t];
    if (tri[0] >= n || tri[1] >= n || tri[2] >= n) throw std::invalid_argument("blush: triangle index out of range");
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = weld(tri[static_cast<std::size_t>(k)]), b = weld(tri[static_cast<std::size_t>((k + 1) % 3)]);
      g.rep[tri[static_cast<std::size_t>(k)]] = a;
      if (a != b) {
        edges.emplace_back(a, b);
        edges.emplace_back(b, a);
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  g.offsets.assign(n + 1, 0);
  for (const auto& [a, b] : edges) ++g.offsets[a + 1];
  for (std::size_t i = 0; i < n; ++i) g.offsets[i + 1] += g.offsets[i];
  g.neighbour.reserve(edges.size());
  g.length.reserve(edges.size());
  for (const auto& [a, b] : edges) {  // sorted by a, so appending fills the CSR in order
    g.neighbour.push_back(b);
    g.length.push_back(glm::length(mesh.rest_positions[a] - mesh.rest_positions[b]));
  }
  return g;
}

}  // namespace

BlushMeshData build_blush_mesh_data(const FaceMesh& mesh, float falloff_m) {
  if (!(falloff_m > 0.0f) || !std::isfinite(falloff_m)) throw std::invalid_argument("blush: falloff must be a positive distance");
  const std::size_t n = mesh.rest_positions.size();
  const Graph g = skin_graph(mesh);
  BlushMeshData data;
  data.mesh = &mesh;
  data.falloff_m = falloff_m;
  for (const FaceRegion& r : mesh.regions) data.responses.push_back(region_response(r.name));

  // Per region: multi-source Dijkstra from its vertices, cut off at the falloff distance.
  // Ties pop in vertex order (pairs compare the index second), so the result is deterministic.
  std::vector<std::vector<std::pair<std::uint32_t, float>>> per_region(mesh.regions.size());
  std::vector<float> dist(n, std::numeric_limits<float>::infinity());
  std::vector<std::uint32_t> touched;
  using Item = std::pair<float, std::uint32_t>;
  for (std::size_t ri = 0; ri < mesh.regions.size(); ++ri) {
    const FaceRegion& region = mesh.regions[ri];
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (std::size_t k = 0; k < region.vertices.size(); ++k) {
      const std::uint32_t v = region.vertices[k];
      if (v >= n || g.rep[v] == none) continue;  // not on the skin
      const float w = k < region.weights.size() ? std::clamp(region.weights[k], 0.0f, 1.0f) : 1.0f;
      const float d0 = (1.0f - w) * falloff_m;
      const std::uint32_t s = g.rep[v];
      if (d0 < dist[s]) {
        if (std::isinf(dist[s])) touched.push_back(s);
        dist[s] = d0;
        queue.emplace(d0, s);
      }
    }
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v]) continue;
      for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
        const std::uint32_t u = g.neighbour[e];
        const float nd = d + g.length[e];
        if (nd < falloff_m && nd < dist[u]) {
          if (std::isinf(dist[u])) touched.push_back(u);
          dist[u] = nd;
          queue.emplace(nd, u);
        }
      }
    }
    std::sort(touched.begin(), touched.end());
    for (const std::uint32_t v : touched) {
      const float s = 1.0f - dist[v] / falloff_m;
      const float w = s * s * (3.0f - 2.0f * s);
      if (w > 1e-3f) per_region[ri].emplace_back(v, w);
      dist[v] = std::numeric_limits<float>::infinity();
    }
    touched.clear();
  }

  // Scatter to every vertex (all members of a welded group read their representative).
  std::vector<std::vector<std::pair<std::uint32_t, float>>> by_rep(n);
  for (std::size_t ri = 0; ri < per_region.size(); ++ri)
    for (const auto& [v, w] : per_region[ri]) by_rep[v].emplace_back(static_cast<std::uint32_t>(ri), w);
  data.offsets.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint32_t count = g.rep[v] == none ? 0u : static_cast<std::uint32_t>(by_rep[g.rep[v]].size());
    data.offsets[v + 1] = data.offsets[v] + count;
    if (count) ++data.influenced_vertices;
  }
  data.region.reserve(data.offsets[n]);
  data.influence.reserve(data.offsets[n]);
  for (std::size_t v = 0; v < n; ++v) {
    if (g.rep[v] == none) continue;
    for (const auto& [r, w] : by_rep[g.rep[v]]) {
      data.region.push_back(r);
      data.influence.push_back(w);
    }
  }
  return data;
}

const BlushMeshData& BlushCache::get(const std::shared_ptr<const FaceMesh>& mesh, float falloff_m) {
  std::erase_if(entries, [](const Entry& e) { return e.mesh.expired(); });
  for (const Entry& e : entries)
    if (e.mesh.lock() == mesh && e.data->falloff_m == falloff_m) return *e.data;
  entries.push_back({mesh, std::make_shared<const BlushMeshData>(build_blush_mesh_data(*mesh, falloff_m))});
  return *entries.back().data;
}

void update_region_blood(SkinTone& tone, std::span<const RegionResponse> responses, const Emotion& emotion, float dt) {
  if (tone.regions.size() != responses.size()) tone.regions.assign(responses.size(), tone.rest);
  for (std::size_t r = 0; r < responses.size(); ++r)
    tone.regions[r] = blush_step(tone.regions[r], blush_target(emotion, responses[r], tone), tone, dt);
}

void shade_vertices(const BlushMeshData& data, std::span<const BloodState> regions, BloodState rest,
                    const skin::BloodSlice& slice, std::vector<glm::vec3>& linear_rgb, std::vector<glm::vec2>& blood) {
  const std::size_t n = data.offsets.size() - 1;
  if (regions.size() != data.responses.size()) throw std::invalid_argument("shade_vertices: region count mismatch");
  linear_rgb.resize(n);
  blood.resize(n);
  const glm::vec3 rest_rgb = slice.linear_rgb(rest.hemoglobin, rest.oxygenation);
  const glm::vec2 rest_blood{rest.hemoglobin, rest.oxygenation};
  // Region deltas from rest, once per call rather than once per influence.
  std::vector<glm::vec2> delta(regions.size());
  for (std::size_t r = 0; r < regions.size(); ++r)
    delta[r] = glm::vec2{regions[r].hemoglobin, regions[r].oxygenation} - rest_blood;
  const std::uint32_t* offsets = data.offsets.data();
  const std::uint32_t* region = data.region.data();
  const float* influence = data.influence.data();
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint32_t begin = offsets[v], end = offsets[v + 1];
    if (begin == end) {
      linear_rgb[v] = rest_rgb;
      blood[v] = rest_blood;
      continue;
    }
    glm::vec2 sum{0.0f};
    float total = 0.0f;
    for (std::uint32_t k = begin; k < end; ++k) {
      sum += influence[k] * delta[region[k]];
      total += influence[k];
    }
    const glm::vec2 b = rest_blood + (total > 1.0f ? sum / total : sum);
    blood[v] = b;
    linear_rgb[v] = slice.linear_rgb(b.x, b.y);
  }
}

void blush_system(World& world) {
  const FaceLibrary* library_ptr = world.try_resource<FaceLibrary>();
  if (!library_ptr) return;  // no faces loaded yet: nothing to colour
  const FaceLibrary& library = *library_ptr;
  const float dt = clock(world).dt();
  auto& cache = world.resource<BlushCache>();
  const skin::SkinTable& table = *world.resource<SkinTableResource>().table;
  const Emotion at_rest{};
  const bool has_emotion = world.is_registered<Emotion>();
  world.view<const Face, SkinTone>().each([&](Entity e, const Face& face, SkinTone& tone) {
    if (face.mesh >= library.meshes.size() || !library.meshes[face.mesh]) return;  // no mesh: nothing to colour
    sanitize(tone);  // gameplay may write anything into SkinTone and Emotion (components/sanitize.hpp)
    const BlushMeshData& data = cache.get(library.meshes[face.mesh], tone.blush.falloff_m);
    Emotion* emotion = has_emotion ? world.try_get<Emotion>(e) : nullptr;
    if (emotion) sanitize(*emotion);
    update_region_blood(tone, data.responses, emotion ? *emotion : at_rest, dt);
    const skin::BloodSlice slice = table.slice(tone.melanin, tone.eumelanin_ratio);
    if (SkinColor* out = world.try_get<SkinColor>(e)) {
      shade_vertices(data, tone.regions, tone.rest, slice, out->linear_rgb, out->blood);
      out->oiliness = tone.oiliness;
      ++out->revision;
    } else {
      SkinColor fresh;
      shade_vertices(data, tone.regions, tone.rest, slice, fresh.linear_rgb, fresh.blood);
      fresh.oiliness = tone.oiliness;
      fresh.revision = 1;
      world.commands().add<SkinColor>(e, std::move(fresh));
    }
  });
}

void install_blush(World& world, Schedule& schedule) {
  world.register_component<SkinTone>("SkinTone", Persistence::state);
  world.register_component<SkinColor>("SkinColor", Persistence::transient);
  world.set_resource<SkinTableResource>("skin_table", default_skin_table(), Persistence::transient);
  world.set_resource<BlushCache>("blush_cache", BlushCache{}, Persistence::transient);
  schedule.add_system(stage::blush, "blush", blush_system);
}

}  // namespace xf
