#pragma once
// A synthetic face for the blush tests: a flat patch of skin with rectangular regions.
#include <memory>
#include <string>

#include <xf/assets/face_mesh.hpp>

namespace xf::test {

// A flat 0.2 m × 0.2 m patch of skin, 81 × 81 vertices, facing +Z, with rectangular regions.
inline std::shared_ptr<FaceMesh> face_patch() {
  auto mesh = std::make_shared<FaceMesh>();
  mesh->name = "patch";
  constexpr int n = 81;
  constexpr float size = 0.2f;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      mesh->rest_positions.emplace_back(size * (static_cast<float>(x) / (n - 1) - 0.5f),
                                        size * (static_cast<float>(y) / (n - 1) - 0.5f), 0.0f);
      mesh->rest_normals.emplace_back(0.0f, 0.0f, 1.0f);
    }
  for (std::uint32_t y = 0; y + 1 < n; ++y)
    for (std::uint32_t x = 0; x + 1 < n; ++x) {
      const std::uint32_t a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      mesh->triangles.push_back({a, b, d});
      mesh->triangles.push_back({a, d, c});
    }
  mesh->triangle_materials.assign(mesh->triangles.size(), MaterialClass::skin);
  const auto region = [&](std::string name, float x0, float x1, float y0, float y1) {
    FaceRegion r;
    r.name = std::move(name);
    for (std::uint32_t v = 0; v < mesh->rest_positions.size(); ++v) {
      const glm::vec3 p = mesh->rest_positions[v];
      if (p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1) {
        r.vertices.push_back(v);
        r.weights.push_back(1.0f);
      }
    }
    mesh->regions.push_back(std::move(r));
  };
  region("forehead_middle", -0.08f, 0.08f, 0.05f, 0.09f);
  region("cheek_left", 0.03f, 0.07f, -0.04f, 0.01f);
  region("cheek_right", -0.07f, -0.03f, -0.04f, 0.01f);
  region("nose", -0.01f, 0.01f, -0.03f, 0.03f);
  region("chin", -0.03f, 0.03f, -0.09f, -0.07f);
  return mesh;
}

}  // namespace xf::test
