#include "xf/render/face_frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

namespace xf::render {
namespace {

// Vertices used by skin triangles (all vertices when the mesh names no skin).
std::vector<char> skin_vertex_mask(const FaceMesh& mesh) {
  std::vector<char> mask(mesh.rest_positions.size(), 0);
  bool any = false;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (t < mesh.triangle_materials.size() && mesh.triangle_materials[t] != MaterialClass::skin) continue;
    for (std::uint32_t v : mesh.triangles[t])
      if (v < mask.size()) mask[v] = 1, any = true;
  }
  if (!any) std::fill(mask.begin(), mask.end(), char{1});
  return mask;
}

// The frontmost skin point above (x, y): the forward-facing skin vertex nearest in x/y, with the
// largest z among those within a few millimetres. Keeps camera targets on the surface.
glm::vec3 surface_point(const FaceMesh& mesh, const std::vector<char>& skin, float x, float y, float z_fallback) {
  for (float radius : {0.004f, 0.008f, 0.016f, 0.032f}) {
    float best_z = -std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < mesh.rest_positions.size(); ++i) {
      if (!skin[i]) continue;
      const glm::vec3& p = mesh.rest_positions[i];
      if (std::abs(p.x - x) > radius || std::abs(p.y - y) > radius) continue;
      if (i < mesh.rest_normals.size() && mesh.rest_normals[i].z < 0.2f) continue;
      best_z = std::max(best_z, p.z);
    }
    if (std::isfinite(best_z)) return {x, y, best_z};
  }
  return {x, y, z_fallback};
}

const FaceRegion* region(const FaceMesh& mesh, std::string_view name) {
  for (const FaceRegion& r : mesh.regions)
    if (r.name == name && !r.vertices.empty()) return &r;
  return nullptr;
}

glm::vec3 region_centroid(const FaceMesh& mesh, const FaceRegion& r) {
  glm::vec3 sum{0.0f};
  float weight = 0.0f;
  for (std::size_t i = 0; i < r.vertices.size(); ++i) {
    if (r.vertices[i] >= mesh.rest_positions.size()) continue;
    const float w = i < r.weights.size() ? r.weights[i] : 1.0f;
    sum += w * mesh.rest_positions[r.vertices[i]];
    weight += w;
  }
  return weight > 0.0f ? sum / weight : glm::vec3(0.0f);
}

glm::vec3 mean_landmarks(const FaceMesh& mesh, std::uint32_t first, std::uint32_t last) {
  glm::vec3 sum{0.0f};
  for (std::uint32_t i = first; i <= last; ++i) sum += mesh.rest_positions[mesh.landmarks[i]];
  return sum / static_cast<float>(last - first + 1);
}

bool landmarks_usable(const FaceMesh& mesh) {
  if (mesh.landmarks.size() != 68) return false;
  return std::all_of(mesh.landmarks.begin(), mesh.landmarks.end(),
                     [&](std::uint32_t v) { return v < mesh.rest_positions.size(); });
}

void finish(FaceFrame& f, const FaceMesh& mesh, const std::vector<char>& skin) {
  // Forehead: brow-to-hairline is about a third of the face (the classic facial thirds).
  f.forehead = surface_point(mesh, skin, f.centre.x, 0.5f * (f.brow_y + f.hairline_y), f.centre.z);
  f.left_cheek = surface_point(mesh, skin, f.left_cheek.x, f.left_cheek.y, f.left_cheek.z);
  f.right_cheek = surface_point(mesh, skin, f.right_cheek.x, f.right_cheek.y, f.right_cheek.z);
  f.height = std::max(f.hairline_y - f.chin.y, 0.01f);
  f.centre.y = 0.5f * (f.hairline_y + f.chin.y);
}

}  // namespace

FaceFrame compute_face_frame(const FaceMesh& mesh) {
  FaceFrame f;
  if (mesh.rest_positions.empty()) return f;
  const std::vector<char> skin = skin_vertex_mask(mesh);

  if (landmarks_usable(mesh)) {
    // 68-point multi-PIE order: jaw 0-16 (chin 8), brows 17-26, nose 27-35 (tip 30), eyes 36-41
    // and 42-47, mouth 48-67. Which eye is the character's left is decided by x, not by index.
    const auto lm = [&](std::uint32_t i) { return mesh.rest_positions[mesh.landmarks[i]]; };
    glm::vec3 eye_a = mean_landmarks(mesh, 36, 41), eye_b = mean_landmarks(mesh, 42, 47);
    if (eye_a.x < eye_b.x) std::swap(eye_a, eye_b);
    f.left_eye = eye_a;
    f.right_eye = eye_b;
    f.nose_tip = lm(30);
    f.mouth = mean_landmarks(mesh, 48, 67);
    f.chin = lm(8);
    float brow_top = -std::numeric_limits<float>::infinity();
    for (std::uint32_t i = 17; i <= 26; ++i) brow_top = std::max(brow_top, lm(i).y);
    f.brow_y = brow_top;
    f.hairline_y = brow_top + 0.5f * (brow_top - f.chin.y);
    f.width = glm::length(lm(16) - lm(0));
    f.forehead_half_width = 0.5f * std::abs(lm(26).x - lm(17).x);
    const glm::vec3 eye_mid = 0.5f * (f.left_eye + f.right_eye);
    f.centre = {eye_mid.x, 0.0f, eye_mid.z};
    const float drop = 0.45f * (eye_mid.y - f.mouth.y);
    f.left_cheek = {f.left_eye.x, f.left_eye.y - drop, f.left_eye.z};
    f.right_cheek = {f.right_eye.x, f.right_eye.y - drop, f.right_eye.z};
    finish(f, mesh, skin);
    return f;
  }

  // No landmarks: the eyeballs, where the mesh has them, fix the scale and position of the face
  // through the usual proportions, in units of the distance between the eyes (IOD, ~63 mm): brows
  // ~0.3 IOD above the pupils, hairline ~1 IOD above, mouth ~1.15 and chin ~1.95 IOD below.
  glm::vec3 eye_sum[2] = {glm::vec3(0.0f), glm::vec3(0.0f)};
  int eye_count[2] = {0, 0};
  for (std::size_t t = 0; t < mesh.triangles.size() && t < mesh.triangle_materials.size(); ++t) {
    if (mesh.triangle_materials[t] != MaterialClass::eye) continue;
    for (std::uint32_t v : mesh.triangles[t]) {
      if (v >= mesh.rest_positions.size()) continue;
      const int side = mesh.rest_positions[v].x >= 0.0f ? 0 : 1;
      eye_sum[side] += mesh.rest_positions[v];
      ++eye_count[side];
    }
  }
  if (eye_count[0] > 0 && eye_count[1] > 0 && mesh.landmarks.size() != 68) {
    f.left_eye = eye_sum[0] / static_cast<float>(eye_count[0]);
    f.right_eye = eye_sum[1] / static_cast<float>(eye_count[1]);
    const float iod = glm::length(f.left_eye - f.right_eye);
    const glm::vec3 mid = 0.5f * (f.left_eye + f.right_eye);
    // Eyeball centres sit behind the lids; bring the points onto the skin in front.
    f.left_eye = surface_point(mesh, skin, f.left_eye.x, f.left_eye.y, f.left_eye.z);
    f.right_eye = surface_point(mesh, skin, f.right_eye.x, f.right_eye.y, f.right_eye.z);
    f.brow_y = mid.y + 0.3f * iod;
    f.hairline_y = mid.y + 1.0f * iod;
    f.chin = surface_point(mesh, skin, mid.x, mid.y - 1.95f * iod, mid.z);
    f.mouth = surface_point(mesh, skin, mid.x, mid.y - 1.15f * iod, mid.z);
    f.nose_tip = surface_point(mesh, skin, mid.x, mid.y - 0.72f * iod, mid.z);
    f.width = 2.3f * iod;
    f.forehead_half_width = 0.9f * iod;
    f.centre = {mid.x, 0.0f, mid.z};
    f.left_cheek = {f.left_eye.x, mid.y - 0.45f * iod, mid.z};
    f.right_cheek = {f.right_eye.x, mid.y - 0.45f * iod, mid.z};
    finish(f, mesh, skin);
    return f;
  }

  // Bounds of the skin, used directly when nothing better is known and to fill gaps.
  glm::vec3 lo{std::numeric_limits<float>::infinity()}, hi{-std::numeric_limits<float>::infinity()};
  for (std::size_t i = 0; i < mesh.rest_positions.size(); ++i)
    if (skin[i]) lo = glm::min(lo, mesh.rest_positions[i]), hi = glm::max(hi, mesh.rest_positions[i]);
  const glm::vec3 mid = 0.5f * (lo + hi);
  const float h = hi.y - lo.y;
  f.width = hi.x - lo.x;
  f.chin = {mid.x, lo.y + 0.02f * h, hi.z};
  f.hairline_y = hi.y - 0.1f * h;
  f.brow_y = f.chin.y + (f.hairline_y - f.chin.y) * (2.0f / 3.0f);
  f.forehead_half_width = 0.3f * f.width;
  const float eye_y = f.chin.y + (f.hairline_y - f.chin.y) * 0.58f;
  f.left_eye = {mid.x + 0.2f * f.width, eye_y, hi.z};
  f.right_eye = {mid.x - 0.2f * f.width, eye_y, hi.z};
  f.nose_tip = {mid.x, f.chin.y + (f.hairline_y - f.chin.y) * 0.4f, hi.z};
  f.mouth = {mid.x, f.chin.y + (f.hairline_y - f.chin.y) * 0.22f, hi.z};
  f.left_cheek = {f.left_eye.x, eye_y - 0.06f * h, hi.z};
  f.right_cheek = {f.right_eye.x, eye_y - 0.06f * h, hi.z};
  f.centre = {mid.x, 0.0f, mid.z};

  // Named regions, where the asset has them, are better than proportions.
  if (const FaceRegion* r = region(mesh, region_names::cheek_left)) f.left_cheek = region_centroid(mesh, *r);
  if (const FaceRegion* r = region(mesh, region_names::cheek_right)) f.right_cheek = region_centroid(mesh, *r);
  if (const FaceRegion* r = region(mesh, region_names::nose)) f.nose_tip = region_centroid(mesh, *r);
  if (const FaceRegion* r = region(mesh, region_names::chin)) f.chin = region_centroid(mesh, *r);
  const FaceRegion* bl = region(mesh, region_names::brow_left);
  const FaceRegion* br = region(mesh, region_names::brow_right);
  if (bl && br) {
    const glm::vec3 a = region_centroid(mesh, *bl), b = region_centroid(mesh, *br);
    f.brow_y = std::max(a.y, b.y) + 0.005f;
    f.hairline_y = f.brow_y + 0.5f * (f.brow_y - f.chin.y);
    f.forehead_half_width = 0.5f * std::abs(a.x - b.x) + 0.02f;
  }
  finish(f, mesh, skin);
  return f;
}

}  // namespace xf::render
