#pragma once
// Collision of free-falling drops with the deformed face: a bounding-volume tree over the mesh's
// triangles, built once per FaceMesh over the rest pose, whose boxes the morph weights move each tick
// (exact for any weights, no rebuild). Contract: `positions` must be the morph of the weights the
// boxes were posed with (missing or non-finite weights count as zero). Design: docs/design.md, Fluid.
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <vector>

#include <xf/assets/face_mesh.hpp>

namespace xf::surface {

struct Box {
  glm::vec3 lo{0.0f}, hi{0.0f};
};

// The node boxes of one posed face, in 16-bit steps of a frame holding every box of the pose, rounded
// outwards: they only pick which triangles get the exact tests, so results are those of float boxes.
struct PosedBoxes {
  struct Node {
    std::array<std::uint16_t, 3> lo{}, hi{};
  };
  glm::vec3 origin{0.0f}, step{1.0f}, inv_step{1.0f};
  bool unbounded = false;  // weights too large to frame (not finite sums): every box is everything
  std::vector<Node> nodes;
  [[nodiscard]] std::size_t bytes() const { return nodes.capacity() * sizeof(Node); }
};

// What a free drop's path did against the face this tick.
struct Contact {
  enum class Kind : std::uint8_t {
    none,     // nothing in the way: still falling
    crossed,  // the segment entered the surface from its front side: it meets it here
    inside,   // no crossing, but an end of the segment was behind the surface (tunnelling guard)
  };
  Kind kind = Kind::none;
  std::uint32_t triangle = 0;
  glm::vec2 barycentric{0.0f};  // weights of corners b and c, inside the triangle
  float depth = 0.0f;           // inside: how far behind the surface that end point was (m)
};

class FaceCollider {
 public:
  static constexpr std::uint32_t leaf_size = 64;  // triangles per leaf at most

  static FaceCollider build(const FaceMesh& mesh);

  // Current node boxes of a face posed with `weights` (node_count() of them).
  void pose(const std::vector<float>& weights, PosedBoxes& boxes) const;

  // The path from `from` to `to` (face space) against the posed face: the earliest front-side
  // crossing of any triangle (every material blocks), else, when the path did not leave through a
  // back side, an end point behind the nearest triangle within `guard` (`to` before `from`).
  // `mesh` must be the one the tree was built from (another one gives no contact).
  [[nodiscard]] Contact collide(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, const PosedBoxes& boxes,
                                glm::vec3 from, glm::vec3 to, float guard) const;

  // The lowest point of the posed face along the unit vector `down`: the largest dot(v, down) over
  // its triangles' corners, found through the boxes (the same float as a full pass over the corners,
  // which is what it does without a tree for `positions`).
  [[nodiscard]] float lowest_along(const FaceMesh& mesh, const std::vector<glm::vec3>& positions,
                                   const PosedBoxes& boxes, glm::vec3 down) const;

  [[nodiscard]] std::size_t node_count() const { return nodes_.size(); }
  // A node's posed box in metres (everything when unbounded); a leaf's triangles (none for an
  // internal node). For tests and drawing.
  [[nodiscard]] Box node_box(const PosedBoxes& boxes, std::size_t node) const;
  [[nodiscard]] std::span<const std::uint32_t> leaf_triangles(std::size_t node) const;
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  struct Node {
    std::uint32_t first = 0;  // leaf: first index into order_; internal: index of the right child
    std::uint32_t count = 0;  // leaf: number of triangles (> 0); internal: 0 (left child = this + 1)
  };
  // How far target k moves the vertices of one leaf along each axis, at weight 1.
  struct Shift {
    std::uint32_t node = 0;
    glm::vec3 lo{0.0f}, hi{0.0f};
  };
  std::vector<Node> nodes_;           // depth-first: a parent before its children
  std::vector<Box> rest_boxes_;       // per node, padded
  std::vector<std::uint32_t> order_;  // triangle indices, leaf by leaf
  // Per entry of order_, that triangle's corners (one dependent load fewer than through order_).
  std::vector<std::array<std::uint32_t, 3>> leaf_corners_;
  // Per entry of order_, the padded rest bounds, one array per bound (lo x, y, z, hi x, y, z):
  // moved with their leaf's shift, they reject most of a leaf without reading its vertices.
  std::array<std::vector<float>, 6> triangle_rest_bounds_;
  std::vector<std::uint32_t> shift_offsets_;  // CSR per morph target into shifts_
  std::vector<Shift> shifts_;
  std::vector<glm::vec3> reach_;  // per target, the largest |shift| of any leaf at weight 1 (pose()'s frame)
  std::uint32_t triangle_count_ = 0;
  std::uint32_t vertex_count_ = 0;
};

}  // namespace xf::surface
