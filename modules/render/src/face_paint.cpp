#include "face_paint.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <xf/math/smoothstep.hpp>

namespace xf::render {
namespace {

bool landmarks_usable(const FaceMesh& mesh) {
  return mesh.landmarks.size() == 68 && std::all_of(mesh.landmarks.begin(), mesh.landmarks.end(),
                                                    [&](std::uint32_t v) { return v < mesh.rest_positions.size(); });
}

// Which surface each triangle is: from its primitive (name + class) where the mesh lists
// primitives, else from triangle_materials alone.
std::vector<SurfaceKind> kinds_of_triangles(const FaceMesh& mesh) {
  std::vector<SurfaceKind> kinds(mesh.triangles.size(), SurfaceKind::skin);
  for (std::size_t t = 0; t < kinds.size() && t < mesh.triangle_materials.size(); ++t)
    kinds[t] = surface_kind_for(mesh.triangle_materials[t], "");
  for (const FacePrimitive& p : mesh.primitives) {
    const SurfaceKind kind = surface_kind_for(p);
    const std::size_t end = std::min<std::size_t>(kinds.size(), std::size_t{p.first_triangle} + p.triangle_count);
    for (std::size_t t = p.first_triangle; t < end; ++t) kinds[t] = kind;
  }
  return kinds;
}

// Distance from p to the polyline, and where along it (0 first point .. 1 last) the nearest point is.
struct PolylineHit {
  float distance = std::numeric_limits<float>::infinity();
  float along = 0.0f;
};
PolylineHit nearest_on_polyline(const std::vector<glm::vec3>& line, const glm::vec3& p) {
  float total = 0.0f;
  for (std::size_t i = 1; i < line.size(); ++i) total += glm::length(line[i] - line[i - 1]);
  PolylineHit best;
  float walked = 0.0f;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const glm::vec3 a = line[i - 1], ab = line[i] - a;
    const float len2 = glm::dot(ab, ab);
    const float s = len2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
    const float d = glm::length(p - (a + s * ab));
    const float len = std::sqrt(len2);
    if (d < best.distance) best = {d, total > 0.0f ? (walked + s * len) / total : 0.0f};
    walked += len;
  }
  return best;
}

// Signed distance in the XY plane to a closed polygon: positive inside.
float signed_distance_xy(const std::vector<glm::vec2>& poly, glm::vec2 p) {
  bool inside = false;
  float d = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const glm::vec2 a = poly[j], b = poly[i], ab = b - a;
    const float len2 = glm::dot(ab, ab);
    const float s = len2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
    d = std::min(d, glm::length(p - (a + s * ab)));
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x)) inside = !inside;
  }
  return inside ? d : -d;
}

// Eyebrows along the landmark brow contours (multi-PIE 17–21 and 22–26, which trace the brow's
// upper edge): thick at the head beside the nose, thinning and fading towards the tail.
void paint_brows_from_landmarks(const FaceMesh& mesh, const std::vector<char>& front_skin,
                                std::vector<glm::vec4>& layers) {
  const auto lm = [&](int i) { return mesh.rest_positions[mesh.landmarks[static_cast<std::size_t>(i)]]; };
  const float face_width = glm::length(lm(16) - lm(0));
  const float centre_x = 0.5f * (lm(0).x + lm(16).x);
  for (const std::array<int, 2> range : {std::array<int, 2>{17, 21}, std::array<int, 2>{22, 26}}) {
    std::vector<glm::vec3> line;
    for (int i = range[0]; i <= range[1]; ++i) line.push_back(lm(i));
    if (std::abs(line.front().x - centre_x) > std::abs(line.back().x - centre_x))
      std::reverse(line.begin(), line.end());
    const float head = 0.040f * face_width, tail = 0.016f * face_width;  // half thickness
    // The contour is the brow's upper edge: the hair lies below it.
    std::vector<glm::vec3> centre = line;
    for (std::size_t i = 0; i < centre.size(); ++i) {
      const float t = static_cast<float>(i) / static_cast<float>(centre.size() - 1);
      centre[i].y -= 0.8f * (head + (tail - head) * t);
    }
    for (std::size_t v = 0; v < mesh.rest_positions.size(); ++v) {
      if (!front_skin[v]) continue;
      const PolylineHit hit = nearest_on_polyline(centre, mesh.rest_positions[v]);
      if (hit.distance > 2.0f * head) continue;
      const float half = head + (tail - head) * hit.along;
      const float density = (1.0f - smoothstep(0.55f * half, 1.15f * half, hit.distance)) *
                            (1.0f - 0.45f * smoothstep(0.55f, 1.0f, hit.along)) * smoothstep(-0.02f, 0.06f, hit.along);
      layers[v].x = std::max(layers[v].x, density);
    }
  }
}

// Lip vermilion: inside the outer lip contour (multi-PIE 48–59), on the front of the face.
void paint_lips_from_landmarks(const FaceMesh& mesh, const std::vector<char>& front_skin,
                               std::vector<glm::vec4>& layers) {
  std::vector<glm::vec2> outer;
  float front_z = -std::numeric_limits<float>::infinity();
  for (int i = 48; i <= 59; ++i) {
    const glm::vec3 p = mesh.rest_positions[mesh.landmarks[static_cast<std::size_t>(i)]];
    outer.emplace_back(p);
    front_z = std::max(front_z, p.z);
  }
  const float mouth_width = glm::length(outer[6] - outer[0]);
  const float soft = 0.03f * mouth_width;
  for (std::size_t v = 0; v < mesh.rest_positions.size(); ++v) {
    if (!front_skin[v] || mesh.rest_positions[v].z < front_z - 0.4f * mouth_width) continue;
    const float sd = signed_distance_xy(outer, glm::vec2(mesh.rest_positions[v]));
    layers[v].y = smoothstep(-soft, soft, sd);
  }
}

// Without landmarks: the brow regions the loader found, and an ellipse around the mouth.
void paint_from_regions(const FaceMesh& mesh, const FaceFrame& frame, const std::vector<char>& front_skin,
                        std::vector<glm::vec4>& layers) {
  for (const FaceRegion& r : mesh.regions) {
    if (r.name != region_names::brow_left && r.name != region_names::brow_right) continue;
    for (std::size_t i = 0; i < r.vertices.size(); ++i)
      if (r.vertices[i] < layers.size() && front_skin[r.vertices[i]])
        layers[r.vertices[i]].x =
            std::max(layers[r.vertices[i]].x, smoothstep(0.3f, 0.8f, i < r.weights.size() ? r.weights[i] : 1.0f));
  }
  const float half_w = 0.17f * frame.width, half_h = 0.055f * frame.width;
  for (std::size_t v = 0; v < mesh.rest_positions.size(); ++v) {
    if (!front_skin[v]) continue;
    const glm::vec3 d = mesh.rest_positions[v] - frame.mouth;
    if (d.z < -0.03f) continue;
    const float e = std::sqrt((d.x / half_w) * (d.x / half_w) + (d.y / half_h) * (d.y / half_h));
    layers[v].y = 1.0f - smoothstep(0.85f, 1.1f, e);
  }
}

// The eyeballs: per side, the centre and radius of the eye vertices (a sphere's centroid is its
// centre), each vertex's offset from the forward (+Z) axis through that centre.
float paint_eyes(const FaceMesh& mesh, const std::vector<SurfaceKind>& vertex_kinds, std::vector<glm::vec4>& eye) {
  const std::size_t nv = mesh.rest_positions.size();
  float iris_radius = 0.0f;
  int eyes = 0;
  for (int side = 0; side < 2; ++side) {
    const auto on_side = [&](std::size_t v) { return (mesh.rest_positions[v].x >= 0.0f) == (side == 0); };
    const auto is_eye = [&](std::size_t v) {
      return vertex_kinds[v] == SurfaceKind::sclera || vertex_kinds[v] == SurfaceKind::iris;
    };
    glm::dvec3 sum{0.0};
    std::size_t count = 0;
    bool has_iris_layer = false;
    for (std::size_t v = 0; v < nv; ++v)
      if (is_eye(v) && on_side(v)) {
        sum += glm::dvec3(mesh.rest_positions[v]);
        ++count;
        has_iris_layer = has_iris_layer || vertex_kinds[v] == SurfaceKind::iris;
      }
    if (count == 0) continue;
    const glm::vec3 centre = glm::vec3(sum / static_cast<double>(count));
    double radius = 0.0;
    for (std::size_t v = 0; v < nv; ++v)
      if (is_eye(v) && on_side(v)) radius += glm::length(mesh.rest_positions[v] - centre);
    radius /= static_cast<double>(count);
    for (std::size_t v = 0; v < nv; ++v) {
      if (!is_eye(v) || !on_side(v)) continue;
      const glm::vec3 q = mesh.rest_positions[v] - centre;
      const float mode = !has_iris_layer ? 2.0f : vertex_kinds[v] == SurfaceKind::sclera ? 1.0f : 3.0f;
      eye[v] = {q.x, q.y, q.z > 0.0f ? 1.0f : 0.0f, mode};
    }
    // An adult iris is ~11.8 mm across on a ~12 mm-radius globe.
    iris_radius += 0.49f * static_cast<float>(radius);
    ++eyes;
  }
  return eyes > 0 ? iris_radius / static_cast<float>(eyes) : 0.006f;
}

// Inside the mouth: 1 at the front of the teeth and gums, falling off with depth behind them
// (the cavity shades the back teeth, tongue and throat).
void paint_cavity(const FaceMesh& mesh, const std::vector<SurfaceKind>& vertex_kinds, std::vector<glm::vec4>& layers) {
  float front = -std::numeric_limits<float>::infinity();
  for (std::size_t v = 0; v < vertex_kinds.size(); ++v)
    if (vertex_kinds[v] == SurfaceKind::teeth || vertex_kinds[v] == SurfaceKind::mouth)
      front = std::max(front, mesh.rest_positions[v].z);
  for (std::size_t v = 0; v < vertex_kinds.size(); ++v)
    if (vertex_kinds[v] == SurfaceKind::teeth || vertex_kinds[v] == SurfaceKind::mouth)
      layers[v].z = std::exp(-(front - mesh.rest_positions[v].z) / 0.012f);
}

// Lash cards: opaque at the root on the lid margin (the card's edge nearest the eyeball),
// see-through at the tip.
void paint_lashes(const FaceMesh& mesh, const std::vector<SurfaceKind>& vertex_kinds, std::vector<glm::vec4>& layers) {
  std::vector<std::size_t> lashes, eyeballs;
  for (std::size_t v = 0; v < vertex_kinds.size(); ++v) {
    if (vertex_kinds[v] == SurfaceKind::lashes) lashes.push_back(v);
    if (vertex_kinds[v] == SurfaceKind::sclera || vertex_kinds[v] == SurfaceKind::iris) eyeballs.push_back(v);
  }
  if (lashes.empty() || eyeballs.empty()) return;
  std::vector<float> distance(lashes.size(), 0.0f);
  float nearest = std::numeric_limits<float>::infinity(), farthest = 0.0f;
  for (std::size_t i = 0; i < lashes.size(); ++i) {
    float best = std::numeric_limits<float>::infinity();
    for (std::size_t e : eyeballs)
      best = std::min(best, glm::length(mesh.rest_positions[lashes[i]] - mesh.rest_positions[e]));
    distance[i] = best;
    nearest = std::min(nearest, best);
    farthest = std::max(farthest, best);
  }
  // Lower lashes (below the eye's middle) are shorter and sparser than the upper ones.
  float eye_y = 0.0f;
  for (std::size_t e : eyeballs) eye_y += mesh.rest_positions[e].y;
  eye_y /= static_cast<float>(eyeballs.size());
  const float length = farthest - nearest;
  for (std::size_t i = 0; i < lashes.size(); ++i) {
    const bool lower = mesh.rest_positions[lashes[i]].y < eye_y;
    const float reach = lower ? 0.35f : 0.75f;
    const float root = length > 0.0f ? 1.0f - smoothstep(0.1f * length, reach * length, distance[i] - nearest) : 1.0f;
    layers[lashes[i]].w = root * (lower ? 0.5f : 1.0f);
  }
}

}  // namespace

FacePaint paint_face(const FaceMesh& mesh, const FaceFrame& frame) {
  const std::size_t nv = mesh.rest_positions.size();
  FacePaint paint;
  paint.triangle_kinds = kinds_of_triangles(mesh);
  paint.vertex_kinds.assign(nv, SurfaceKind::skin);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t v : mesh.triangles[t])
      if (v < nv) paint.vertex_kinds[v] = paint.triangle_kinds[t];
  paint.layers.assign(nv, glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
  paint.eye.assign(nv, glm::vec4(0.0f));

  std::vector<char> front_skin(nv, 0);
  for (std::size_t v = 0; v < nv; ++v)
    front_skin[v] =
        paint.vertex_kinds[v] == SurfaceKind::skin && v < mesh.rest_normals.size() && mesh.rest_normals[v].z > -0.2f;
  if (landmarks_usable(mesh)) {
    paint_brows_from_landmarks(mesh, front_skin, paint.layers);
    paint_lips_from_landmarks(mesh, front_skin, paint.layers);
  } else {
    paint_from_regions(mesh, frame, front_skin, paint.layers);
  }
  paint.iris_radius = paint_eyes(mesh, paint.vertex_kinds, paint.eye);
  paint_cavity(mesh, paint.vertex_kinds, paint.layers);
  paint_lashes(mesh, paint.vertex_kinds, paint.layers);

  paint.region.assign(nv, 0.0f);
  std::vector<float> best(nv, 0.0f);
  for (std::size_t r = 0; r < mesh.regions.size(); ++r) {
    const FaceRegion& region = mesh.regions[r];
    for (std::size_t i = 0; i < region.vertices.size(); ++i) {
      const std::uint32_t v = region.vertices[i];
      const float w = i < region.weights.size() ? region.weights[i] : 1.0f;
      if (v < nv && w > best[v]) best[v] = w, paint.region[v] = static_cast<float>(r + 1);
    }
  }

  paint.curvature.assign(nv, 0.0f);
  std::vector<float> edges(nv, 0.0f);
  for (const auto& tri : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = tri[static_cast<std::size_t>(e)], b = tri[static_cast<std::size_t>((e + 1) % 3)];
      if (a >= nv || b >= nv || a >= mesh.rest_normals.size() || b >= mesh.rest_normals.size()) continue;
      const float len = glm::length(mesh.rest_positions[a] - mesh.rest_positions[b]);
      if (!(len > 0.0f)) continue;
      const float k = glm::length(mesh.rest_normals[a] - mesh.rest_normals[b]) / len;
      if (!std::isfinite(k)) continue;
      paint.curvature[a] += k, paint.curvature[b] += k;
      edges[a] += 1.0f, edges[b] += 1.0f;
    }
  for (std::size_t v = 0; v < nv; ++v) paint.curvature[v] = edges[v] > 0.0f ? paint.curvature[v] / edges[v] : 0.0f;
  return paint;
}

std::vector<float> sweat_zone(const FaceMesh& mesh, const FacePaint& paint, const FaceFrame& frame) {
  const std::size_t nv = mesh.rest_positions.size();
  std::vector<float> zone(nv, 0.0f);
  bool from_regions = false;
  for (const FaceRegion& r : mesh.regions) {
    if (r.name != region_names::forehead_left && r.name != region_names::forehead_middle &&
        r.name != region_names::forehead_right)
      continue;
    for (std::size_t i = 0; i < r.vertices.size(); ++i) {
      if (r.vertices[i] >= nv) continue;
      zone[r.vertices[i]] = std::min(1.0f, zone[r.vertices[i]] + (i < r.weights.size() ? r.weights[i] : 1.0f));
      from_regions = true;
    }
  }
  if (from_regions) return zone;
  for (std::size_t v = 0; v < nv; ++v) {
    if (paint.vertex_kinds[v] != SurfaceKind::skin) continue;
    const glm::vec3 p = mesh.rest_positions[v];
    const glm::vec3 n = v < mesh.rest_normals.size() ? mesh.rest_normals[v] : glm::vec3(0, 0, 1);
    const float hw = frame.forehead_half_width;
    zone[v] = smoothstep(frame.brow_y + 0.002f, frame.brow_y + 0.008f, p.y) *
              (1.0f - smoothstep(frame.hairline_y - 0.012f, frame.hairline_y + 0.004f, p.y)) *
              (1.0f - smoothstep(hw * 0.95f, hw * 1.25f, std::abs(p.x - frame.centre.x))) * smoothstep(0.1f, 0.4f, n.z);
  }
  return zone;
}

}  // namespace xf::render
