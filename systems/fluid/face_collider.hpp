#pragma once
// Collision of free-falling drops with the deformed face: a bounding-volume hierarchy over the
// mesh's triangles, built once per FaceMesh over the rest pose, whose boxes are moved each tick by
// the morph weights instead of being rebuilt from the deformed vertices.
//
// Why the weights: Face::positions = rest + Σ_k w_k · δ_k (apply_morph_targets, and the FACS
// deformer, which gives the same bits). For a leaf, every vertex's displacement along an axis lies
// in Σ_k [min_v w_k δ_kv, max_v w_k δ_kv] over the leaf's vertices v, so the leaf's current box is
// its rest box translated and grown by that interval — exact for any weights (negative or above 1
// too), and per tick it costs one pass over the sparse (target, leaf) intervals of the targets
// whose weight is not zero, plus a bottom-up union of the internal nodes: 2k boxes for the ICT
// head's 52k triangles in leaves of up to 64 (24 KiB in 16-bit steps, see PosedBoxes; one set per
// thread), done only for a face with a falling drop and skipped when the thread's last face had the
// same mesh and weights. (A bound by Σ_k |δ_k| at weight 1 is valid for weights in [0, 1] but is up
// to 20 cm on the ICT mouth, which would put the whole head in every query.) Inside a leaf, each
// triangle's rest box moved by the leaf's shift rejects most triangles before their scattered
// vertices are read; a leaf's 64 are tested at once, without a branch each, so leaves of 64 cost
// no more than leaves of 32 did and halve the per-thread boxes.
//
// Contract: Face::positions must be the morph of Face::morph_weights (missing or non-finite
// weights count as zero), as the expression stage writes them. The boxes carry a 10 µm pad for
// rounding.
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

// The node boxes of one posed face, as 16-bit steps of a frame that holds every box the pose can
// have: 12 bytes a node instead of 24 (these are per thread, and count in the memory per
// particle). Every rounding is outwards, so a box only ever holds more than the exact one: the
// boxes only decide which triangles get the exact tests, and every triangle whose own box meets a
// query still gets them — the results are those of exact float boxes, bit for bit.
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
  static constexpr std::uint32_t leaf_size = 64;  // triangles per leaf at most (see the top of this file)

  static FaceCollider build(const FaceMesh& mesh);

  // Current node boxes of a face posed with `weights` (node_count() of them).
  void pose(const std::vector<float>& weights, PosedBoxes& boxes) const;

  // The path of a drop from `from` to `to` (face space, this tick) against the face whose current
  // vertices are `positions` (and node boxes `boxes` from pose()): the earliest front-side crossing
  // of any triangle (every material blocks: skin, eyeball, teeth, lashes...), else — when the path
  // did not leave through a back side — an end point lying behind the nearest triangle within
  // `guard` of it (a drop released just off the skin that the moving skin overtook, or one that
  // slipped through a crack), `to` before `from`. The tree keeps the corners of the mesh it was
  // built from, so `mesh` must be that one (collider_for keys colliders by mesh); another mesh is
  // recognised only by its vertex or triangle count, and then the answer is no contact.
  [[nodiscard]] Contact collide(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, const PosedBoxes& boxes,
                                glm::vec3 from, glm::vec3 to, float guard) const;

  // The lowest point of the posed face along the unit vector `down`: the largest dot(v, down) over
  // the corners v of its triangles (`positions` and `boxes` as for collide(), so the same contract:
  // positions are the morph of the weights the boxes were posed with). A search of the boxes that
  // reads only the vertices of leaves whose box reaches below the best corner found so far (a few
  // leaves, instead of every vertex of the face); the same float as the full pass over the
  // corners. Without a tree for `positions` (a mesh without triangles, another mesh)
  // it is the full pass over every vertex.
  [[nodiscard]] float lowest_along(const FaceMesh& mesh, const std::vector<glm::vec3>& positions,
                                   const PosedBoxes& boxes, glm::vec3 down) const;

  [[nodiscard]] std::size_t node_count() const { return nodes_.size(); }
  // What a node's posed box holds, in metres (everything when the pose is unbounded); the
  // triangles of a leaf node (none for an internal one). For tests and for drawing the tree.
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
  std::vector<Node> nodes_;                 // depth-first: a parent before its children
  std::vector<Box> rest_boxes_;             // per node, padded
  std::vector<std::uint32_t> order_;        // triangle indices, leaf by leaf
  // Per entry of order_, that triangle's corners (the mesh's triangles in leaf order): the exact
  // tests and lowest_along() read a leaf's corners from here, one dependent load fewer than through
  // order_.
  std::vector<std::array<std::uint32_t, 3>> leaf_corners_;
  // Per entry of order_, padded, one array per bound (lo x, y, z, hi x, y, z: a leaf's triangles
  // are tested against a query several at a time): moved with their leaf's
  // shift, they reject most of a leaf without touching the (scattered) vertices.
  std::array<std::vector<float>, 6> triangle_rest_bounds_;
  std::vector<std::uint32_t> shift_offsets_;  // CSR per morph target into shifts_
  std::vector<Shift> shifts_;
  std::vector<glm::vec3> reach_;  // per target, the largest |shift| of any leaf at weight 1 (pose()'s frame)
  std::uint32_t triangle_count_ = 0;
  std::uint32_t vertex_count_ = 0;
};

}  // namespace xf::surface
