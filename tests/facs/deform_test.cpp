// Sparse morph blend and seam-consistent area-weighted normals on a small synthetic mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include <xf/facs/deform.hpp>
#include <xf/math/rng.hpp>

namespace xf::facs {
namespace {

// A 6x4 grid of quads in the XY plane (z = 0), split along column 3 into two UV islands: the
// vertices on that column exist twice, welded together (as exporters split at UV seams).
FaceMesh seam_grid() {
  FaceMesh m;
  const int cols = 6, rows = 4, seam = 3;
  auto add = [&](int x, int y) {
    m.rest_positions.emplace_back(0.01f * static_cast<float>(x), 0.01f * static_cast<float>(y), 0.0f);
    m.rest_normals.emplace_back(0.0f, 0.0f, 1.0f);
    return static_cast<std::uint32_t>(m.rest_positions.size() - 1);
  };
  std::vector<std::vector<std::uint32_t>> left(static_cast<std::size_t>(rows + 1)),
      right(static_cast<std::size_t>(rows + 1));
  for (int y = 0; y <= rows; ++y)
    for (int x = 0; x <= cols; ++x) {
      if (x <= seam) left[static_cast<std::size_t>(y)].push_back(add(x, y));
      if (x >= seam) right[static_cast<std::size_t>(y)].push_back(add(x, y));
    }
  auto id = [&](int x, int y) {  // left island up to and including the seam column
    return x <= seam ? left[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)]
                     : right[static_cast<std::size_t>(y)][static_cast<std::size_t>(x - seam)];
  };
  auto id_right = [&](int x, int y) { return right[static_cast<std::size_t>(y)][static_cast<std::size_t>(x - seam)]; };
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      // Quads right of the seam use the right island's copy of the seam column.
      auto v = [&](int xx, int yy) { return x >= seam ? id_right(xx, yy) : id(xx, yy); };
      m.triangles.push_back({v(x, y), v(x + 1, y), v(x + 1, y + 1)});
      m.triangles.push_back({v(x, y), v(x + 1, y + 1), v(x, y + 1)});
    }
  m.triangle_materials.assign(m.triangles.size(), MaterialClass::skin);
  m.topology.weld.resize(m.rest_positions.size());
  for (std::uint32_t v = 0; v < m.rest_positions.size(); ++v) m.topology.weld[v] = v;
  for (int y = 0; y <= rows; ++y) m.topology.weld[id_right(seam, y)] = id(seam, y);
  // Two overlapping targets: a bump around the seam (moving both copies alike) and a ramp.
  MorphTarget bump{"bump", {}, {}, {}, {}, 0.0f}, ramp{"ramp", {}, {}, {}, {}, 0.0f};
  for (std::uint32_t v = 0; v < m.rest_positions.size(); ++v) {
    const glm::vec3 p = m.rest_positions[v];
    const float d = std::abs(p.x - 0.03f) + std::abs(p.y - 0.02f);
    if (d < 0.025f) {
      bump.vertices.push_back(v);
      bump.position_deltas.emplace_back(0.0f, 0.0f, 0.004f * (1.0f - d / 0.025f));
    }
    if (p.x > 0.035f) {
      ramp.vertices.push_back(v);
      ramp.position_deltas.emplace_back(0.0f, 0.002f * p.x / 0.06f, 0.001f);
    }
  }
  m.morph_targets = {bump, ramp};
  return m;
}

bool same_bits(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)) == 0;
}

TEST(FacsDeform, IncrementalUpdateIsBitIdenticalToAFullRebuild) {
  const FaceMesh mesh = seam_grid();
  const DeformCache cache = DeformCache::build(mesh);
  DeformState inc, ref;
  std::vector<glm::vec3> p_inc, n_inc, p_ref, n_ref;
  std::vector<float> w(2, 0.0f);
  deform_full(mesh, cache, inc, w, p_inc, n_inc);
  Pcg32 rng = Pcg32::seeded(3);
  for (int step = 0; step < 50; ++step) {
    std::vector<std::uint32_t> changed;
    for (std::uint32_t t = 0; t < 2; ++t) {
      if (rng.uniform01() < 0.6f) {
        w[t] = rng.uniform01();
        changed.push_back(t);
      }
    }
    deform_changed(mesh, cache, inc, changed, w, p_inc, n_inc);
    deform_full(mesh, cache, ref, w, p_ref, n_ref);
    ASSERT_TRUE(same_bits(p_inc, p_ref)) << "step " << step;
    ASSERT_TRUE(same_bits(n_inc, n_ref)) << "step " << step;
  }
}

TEST(FacsDeform, BlendIsRestPlusWeightedDeltas) {
  const FaceMesh mesh = seam_grid();
  const DeformCache cache = DeformCache::build(mesh);
  DeformState s;
  std::vector<glm::vec3> p, n;
  deform_full(mesh, cache, s, {0.0f, 0.0f}, p, n);
  EXPECT_TRUE(same_bits(p, mesh.rest_positions)) << "zero weights give the rest pose exactly";
  deform_full(mesh, cache, s, {0.5f, 1.0f}, p, n);
  for (std::size_t k = 0; k < mesh.morph_targets[0].vertices.size(); ++k) {
    const std::uint32_t v = mesh.morph_targets[0].vertices[k];
    glm::vec3 expect = mesh.rest_positions[v] + 0.5f * mesh.morph_targets[0].position_deltas[k];
    const auto& r = mesh.morph_targets[1];
    for (std::size_t j = 0; j < r.vertices.size(); ++j)
      if (r.vertices[j] == v) expect += r.position_deltas[j];
    EXPECT_NEAR(glm::length(p[v] - expect), 0.0f, 1e-7f);
  }
}

TEST(FacsDeform, NormalsAreUnitAreaWeightedAndSharedAcrossTheSeam) {
  const FaceMesh mesh = seam_grid();
  const DeformCache cache = DeformCache::build(mesh);
  DeformState s;
  std::vector<glm::vec3> p, n;
  deform_full(mesh, cache, s, {1.0f, 0.0f}, p, n);
  for (const glm::vec3& x : n) EXPECT_NEAR(glm::length(x), 1.0f, 1e-5f);
  std::size_t seam_pairs = 0;
  for (std::uint32_t v = 0; v < mesh.rest_positions.size(); ++v) {
    const std::uint32_t rep = mesh.topology.weld[v];
    if (rep == v) continue;
    ++seam_pairs;
    EXPECT_EQ(n[v], n[rep]) << "seam copies share one normal";
  }
  EXPECT_EQ(seam_pairs, 5u);
  // Against a direct area-weighted sum for one interior seam vertex (all triangles of its group).
  std::uint32_t rep = 0;
  for (std::uint32_t v = 0; v < mesh.rest_positions.size(); ++v)
    if (mesh.topology.weld[v] != v) {
      rep = mesh.topology.weld[v];
      break;
    }
  glm::vec3 sum(0.0f);
  for (const auto& t : mesh.triangles) {
    bool touches = false;
    for (std::uint32_t c : t) touches = touches || mesh.topology.weld[c] == rep;
    if (touches) sum += glm::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
  }
  EXPECT_NEAR(glm::length(glm::normalize(sum) - n[rep]), 0.0f, 1e-5f);
  // The bump tilts normals away from +Z.
  float min_z = 1.0f;
  for (const glm::vec3& x : n) min_z = std::min(min_z, x.z);
  EXPECT_LT(min_z, 0.99f);
}

TEST(FacsDeform, DegenerateNeighbourhoodsNeverProduceNaN) {
  FaceMesh m;
  m.rest_positions = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  m.rest_normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  const DeformCache cache = DeformCache::build(m);
  DeformState s;
  std::vector<glm::vec3> p, n;
  deform_full(m, cache, s, {}, p, n);
  for (const glm::vec3& x : n) {
    EXPECT_TRUE(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z));
    EXPECT_EQ(x, glm::vec3(0, 1, 0)) << "falls back to the rest normal";
  }
}

TEST(FacsDeform, RejectsInconsistentInput) {
  FaceMesh m = seam_grid();
  m.triangles.push_back({0, 1, 9999});
  EXPECT_THROW((void)DeformCache::build(m), std::invalid_argument);
  FaceMesh ok = seam_grid();
  const DeformCache cache = DeformCache::build(ok);
  DeformState s;
  std::vector<glm::vec3> p, n;
  EXPECT_THROW(deform_full(ok, cache, s, {1.0f}, p, n), std::invalid_argument);
  EXPECT_THROW(deform_changed(ok, cache, s, {0}, {1.0f, 0.0f}, p, n), std::invalid_argument) << "no full deform yet";
}

}  // namespace
}  // namespace xf::facs
