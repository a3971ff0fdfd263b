// The face collider (xf/surface/collider.hpp) on the ICT head, without a world: it finds what a
// brute-force test finds on a posed face, its posed boxes hold their triangles, its lowest point is
// the brute-force one, and paths below that point meet nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include <xf/math/rng.hpp>
#include <xf/surface/collider.hpp>
#include <xf/surface/geometry.hpp>

#include "face_fixture.hpp"

namespace {

using namespace xf;

#define REQUIRE_HEAD()                                                               \
  do {                                                                               \
    std::string why;                                                                 \
    if (!xf::test::ict_head(&why)) GTEST_FAIL() << "ICT head did not load: " << why; \
  } while (0)

// Earliest front-side crossing of the segment over every triangle (brute force), or none.
std::optional<std::pair<std::uint32_t, float>> brute_first_crossing(const FaceMesh& mesh,
                                                                    const std::vector<glm::vec3>& pos, glm::vec3 from,
                                                                    glm::vec3 to) {
  std::optional<std::pair<std::uint32_t, float>> best;
  const glm::vec3 dir = to - from;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& k = mesh.triangles[t];
    const glm::vec3 a = pos[k[0]], e1 = pos[k[1]] - a, e2 = pos[k[2]] - a;
    const float det = glm::dot(e1, glm::cross(dir, e2));
    if (!(det > 0.0f)) continue;
    const glm::vec3 s = from - a, q = glm::cross(s, e1);
    const float u = glm::dot(s, glm::cross(dir, e2)) / det, v = glm::dot(dir, q) / det, th = glm::dot(e2, q) / det;
    if (u < 0.0f || v < 0.0f || u + v > 1.0f || th < 0.0f || th > 1.0f) continue;
    if (!best || th < best->second) best = std::pair{t, th};
  }
  return best;
}

// Random segments through the face region on a face posed with `weights`: the collider's boxes
// (moved by the weights, not rebuilt, and kept in 16-bit steps) must never hide the first
// crossing. Returns how many segments crossed the face.
int expect_brute_force_crossings(const std::vector<float>& weights) {
  const auto mesh = xf::test::ict_head();
  const auto collider = surface::FaceCollider::build(*mesh);
  std::vector<glm::vec3> pos;
  apply_morph_targets(*mesh, weights, pos);
  surface::PosedBoxes boxes;
  collider.pose(weights, boxes);
  EXPECT_EQ(boxes.nodes.size(), collider.node_count());
  Pcg32 rng = Pcg32::seeded(5);
  int crossings = 0;
  for (int i = 0; i < 120; ++i) {
    // From in front of (or just under) the face towards points around it, 1–8 cm long.
    // (Each draw its own declarator: a call's arguments are evaluated in an order of the compiler's.)
    const float tx = rng.uniform(-0.07f, 0.07f), ty = rng.uniform(-0.09f, 0.10f), tz = rng.uniform(0.05f, 0.13f);
    const float dx = rng.uniform(-0.5f, 0.5f), dy = rng.uniform(-1.0f, 0.5f), dz = rng.uniform(-1.0f, -0.2f);
    const glm::vec3 target(tx, ty, tz);
    const glm::vec3 dir = glm::normalize(glm::vec3(dx, dy, dz));
    const float len = rng.uniform(0.01f, 0.08f);
    const glm::vec3 from = target - dir * (0.5f * len), to = target + dir * (0.5f * len);
    const auto expected = brute_first_crossing(*mesh, pos, from, to);
    const surface::Contact got = collider.collide(*mesh, pos, boxes, from, to, 0.0f);
    SCOPED_TRACE("segment " + std::to_string(i));
    if (!expected) {
      EXPECT_EQ(got.kind, surface::Contact::Kind::none);
      continue;
    }
    ++crossings;
    EXPECT_EQ(got.kind, surface::Contact::Kind::crossed);
    if (got.kind != surface::Contact::Kind::crossed) continue;
    // The same triangle, or one meeting the path at the same point (a shared edge).
    const glm::vec3 hit = surface::point_on(*mesh, pos, got.triangle, got.barycentric);
    EXPECT_LT(glm::length(hit - (from + expected->second * (to - from))), 1e-5f);
  }
  return crossings;
}

// Weights inside and outside [0, 1].
TEST(FaceCollider, FindsTheBruteForceFirstCrossingOnAPosedFace) {
  REQUIRE_HEAD();
  const auto mesh = xf::test::ict_head();
  EXPECT_GT(expect_brute_force_crossings(xf::test::morph(
                *mesh, {{"jawOpen", 1.0f}, {"browInnerUp_L", 1.5f}, {"mouthSmile_R", -0.5f}, {"cheekPuff_L", 0.7f}})),
            40);
}

// The 16-bit boxes of a pose hold every triangle of their leaf as the weights deform it: with
// ordinary weights (steps of a few µm), with a weight of 10^5 that throws part of the mouth
// hundreds of metres off (the frame grows with it, each step is centimetres), and with every
// weight near the float maximum (a frame of ~10^37 m: the boxes hold, if uselessly).
TEST(FaceCollider, PosedBoxesHoldEveryTriangleOfTheirLeaf) {
  REQUIRE_HEAD();
  const auto mesh = xf::test::ict_head();
  const auto collider = surface::FaceCollider::build(*mesh);
  const std::vector<std::vector<float>> poses = {
      xf::test::morph(*mesh, {{"jawOpen", 1.0f}, {"browInnerUp_L", 1.5f}, {"mouthSmile_R", -0.5f}}),
      xf::test::morph(*mesh, {{"browInnerUp_L", 1.0f}, {"mouthPucker", 1.0e5f}}),
      std::vector<float>(mesh->morph_targets.size(), 3.0e38f)};
  for (std::size_t k = 0; k < poses.size(); ++k) {
    SCOPED_TRACE("pose " + std::to_string(k));
    std::vector<glm::vec3> pos;
    apply_morph_targets(*mesh, poses[k], pos);
    surface::PosedBoxes boxes;
    collider.pose(poses[k], boxes);
    std::size_t leaves = 0, checked = 0;
    for (std::size_t node = 0; node < collider.node_count(); ++node) {
      const std::span<const std::uint32_t> triangles = collider.leaf_triangles(node);
      if (triangles.empty()) continue;
      ++leaves;
      const surface::Box box = collider.node_box(boxes, node);
      for (std::uint32_t t : triangles)
        for (std::uint32_t v : mesh->triangles[t]) {
          if (!std::isfinite(pos[v].x + pos[v].y + pos[v].z)) continue;
          ++checked;
          ASSERT_TRUE(glm::all(glm::lessThanEqual(box.lo, pos[v])) && glm::all(glm::lessThanEqual(pos[v], box.hi)))
              << "leaf " << node << " vertex " << v;
        }
    }
    EXPECT_GT(leaves, 1000u);
    EXPECT_GT(checked, 3 * mesh->triangles.size() / 2);
  }
}

// The lowest point of a posed face along gravity, found through the boxes, is exactly the largest
// dot(corner, down) over every triangle corner: upright and tilted heads (gravity in face space
// then leans), the rest pose, a posed one and one with every weight near the float maximum (boxes
// of ~10^37 m), and with no posed boxes at all (nothing to prune with: every leaf is read).
TEST(FaceCollider, LowestPointAlongGravityIsTheBruteForceOne) {
  REQUIRE_HEAD();
  const auto mesh = xf::test::ict_head();
  const auto collider = surface::FaceCollider::build(*mesh);
  const std::vector<std::vector<float>> poses = {
      std::vector<float>(mesh->morph_targets.size(), 0.0f),
      xf::test::morph(*mesh, {{"jawOpen", 1.0f}, {"browInnerUp_L", 1.5f}, {"mouthSmile_R", -0.5f}}),
      std::vector<float>(mesh->morph_targets.size(), 3.0e38f)};
  // Straight down, and directions all round (a box's corner leads the search where the mesh's
  // lowest corner lies in another leaf's box).
  std::vector<glm::vec3> downs = {{0.0f, -1.0f, 0.0f}};
  Pcg32 rng = Pcg32::seeded(17);
  while (downs.size() < 48) {
    const float x = rng.uniform(-1.0f, 1.0f), y = rng.uniform(-1.0f, 1.0f), z = rng.uniform(-1.0f, 1.0f);
    const glm::vec3 d(x, y, z);
    if (glm::length(d) > 0.1f) downs.push_back(glm::normalize(d));
  }
  for (std::size_t k = 0; k < poses.size(); ++k) {
    std::vector<glm::vec3> pos;
    apply_morph_targets(*mesh, poses[k], pos);
    surface::PosedBoxes boxes;
    collider.pose(poses[k], boxes);
    for (const glm::vec3 down : downs) {
      float expected = -std::numeric_limits<float>::infinity();
      for (const auto& tri : mesh->triangles)
        for (const std::uint32_t v : tri) expected = std::max(expected, glm::dot(pos[v], down));
      SCOPED_TRACE("pose " + std::to_string(k) + " down " + std::to_string(down.x) + "," + std::to_string(down.y) +
                   "," + std::to_string(down.z));
      EXPECT_EQ(collider.lowest_along(*mesh, pos, boxes, down), expected);
      EXPECT_EQ(collider.lowest_along(*mesh, pos, surface::PosedBoxes{}, down), expected);
    }
  }
}

// The SPH stage skips the collider for a falling drop whose path lies more than two guards below
// the face's lowest point along gravity: the collider must answer "none" for such paths, along
// gravity straight down and tilted (a character lying or leaning), falling, drifting sideways or
// rising a little; and the same paths raised into the face must meet it (or the check proves
// nothing).
TEST(FaceCollider, PathsBelowTheLowestPointMeetNothing) {
  REQUIRE_HEAD();
  const auto mesh = xf::test::ict_head();
  const auto collider = surface::FaceCollider::build(*mesh);
  const std::vector<float> weights = xf::test::morph(*mesh, {{"jawOpen", 1.0f}, {"browInnerUp_L", 1.0f}});
  std::vector<glm::vec3> pos;
  apply_morph_targets(*mesh, weights, pos);
  surface::PosedBoxes boxes;
  collider.pose(weights, boxes);
  const float guard = 5e-4f;
  Pcg32 rng = Pcg32::seeded(29);
  std::vector<glm::vec3> downs = {{0.0f, -1.0f, 0.0f}};
  while (downs.size() < 12) {
    const float x = rng.uniform(-1.0f, 1.0f), y = rng.uniform(-1.0f, 1.0f), z = rng.uniform(-1.0f, 1.0f);
    if (const glm::vec3 d(x, y, z); glm::length(d) > 0.1f) downs.push_back(glm::normalize(d));
  }
  int below = 0, raised_hits = 0;
  for (const glm::vec3& down : downs) {
    SCOPED_TRACE("down " + std::to_string(down.x) + "," + std::to_string(down.y) + "," + std::to_string(down.z));
    const float clear_below = collider.lowest_along(*mesh, pos, boxes, down) + 2.0f * guard;
    // Two directions across gravity, and how far the head reaches along them.
    const glm::vec3 u =
        glm::normalize(glm::cross(down, std::abs(down.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
    const glm::vec3 w = glm::cross(down, u);
    glm::vec2 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& v : pos) {
      const glm::vec2 across(glm::dot(v, u), glm::dot(v, w));
      lo = glm::min(lo, across);
      hi = glm::max(hi, across);
    }
    for (int i = 0; i < 170; ++i) {
      // From up to 1 mm past the line, anywhere under the head; up to 4 cm on (a fast drop's tick),
      // down or across, or back up by less than it started past the line.
      const float a = rng.uniform(lo.x, hi.x), b = rng.uniform(lo.y, hi.y), past = rng.uniform(1e-6f, 1e-3f);
      const float da = rng.uniform(-0.01f, 0.01f), db = rng.uniform(-0.01f, 0.01f);
      const float dd = rng.uniform(-0.9f * past, 0.04f);
      const glm::vec3 from = a * u + b * w + (clear_below + past) * down;
      const glm::vec3 to = from + da * u + db * w + dd * down;
      if (!(glm::dot(from, down) > clear_below && glm::dot(to, down) > clear_below)) continue;  // rounding at the line
      ++below;
      EXPECT_EQ(collider.collide(*mesh, pos, boxes, from, to, guard).kind, surface::Contact::Kind::none);
      // The same path raised against gravity to 2 cm above a random vertex of the head.
      const glm::vec3& v = pos[rng.below(static_cast<std::uint32_t>(pos.size()))];
      const glm::vec3 up = -(glm::dot(from, down) - glm::dot(v, down) + 0.02f) * down;
      raised_hits +=
          collider.collide(*mesh, pos, boxes, from + up, to + up, guard).kind != surface::Contact::Kind::none;
    }
  }
  EXPECT_GT(below, 1900);
  EXPECT_GT(raised_hits, 100);
}
TEST(FaceCollider, RestPoseBoxesHoldEveryTriangle) {
  REQUIRE_HEAD();
  const auto mesh = xf::test::ict_head();
  const auto collider = surface::FaceCollider::build(*mesh);
  surface::PosedBoxes boxes;
  collider.pose({}, boxes);
  // A zero-length path at each triangle's centroid, nudged behind it: found inside, on it.
  int found = 0, tried = 0;
  for (std::uint32_t t = 0; t < mesh->triangles.size(); t += 97) {
    const auto& k = mesh->triangles[t];
    const auto& p = mesh->rest_positions;
    const glm::vec3 c = (p[k[0]] + p[k[1]] + p[k[2]]) / 3.0f;
    const glm::vec3 n = surface::triangle_normal(*mesh, p, t);
    const surface::Contact got = collider.collide(*mesh, p, boxes, c - n * 1e-4f, c - n * 1e-4f, 5e-4f);
    ++tried;
    if (got.kind == surface::Contact::Kind::inside && got.depth <= 1.01e-4f) ++found;
  }
  // Thin or folded places (lashes, the lid margin) can put another triangle nearer: nearly all.
  EXPECT_GE(found, tried * 9 / 10);
}

}  // namespace
