#include "xf/surface/collider.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "leaf_test.hpp"
#include "xf/fluid/sph.hpp"
#include "xf/surface/geometry.hpp"

namespace xf::surface {

namespace {

constexpr float box_pad = 1.0e-5f;          // m: rounding of the morph sums (µm-scale) with room to spare
constexpr float barycentric_slack = 1e-5f;  // a path through a shared edge hits one of its two triangles

Box point_box(glm::vec3 p) { return {p, p}; }
void grow(Box& b, glm::vec3 p) {
  b.lo = glm::min(b.lo, p);
  b.hi = glm::max(b.hi, p);
}
Box merge(const Box& a, const Box& b) { return {glm::min(a.lo, b.lo), glm::max(a.hi, b.hi)}; }
bool overlaps(const Box& a, const Box& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y && a.lo.z <= b.hi.z &&
         b.lo.z <= a.hi.z;
}

struct Builder {
  std::vector<glm::vec3> centroid;
  std::vector<std::uint32_t>& order;
  std::vector<std::uint32_t>& node_first;
  std::vector<std::uint32_t>& node_count;

  // Median split on the longest axis of the centroids. Under the total order (coordinate, index)
  // the halves are the same sets on every standard library; only the order inside a leaf is
  // unspecified, so leaves are sorted by index (the traversal order decides ties).
  void build(std::uint32_t first, std::uint32_t count) {
    const auto self = static_cast<std::uint32_t>(node_first.size());
    node_first.push_back(first);
    node_count.push_back(count);
    const auto begin = order.begin() + first, end = begin + count;
    if (count <= FaceCollider::leaf_size) {
      std::sort(begin, end);
      return;
    }
    Box cb = point_box(centroid[order[first]]);
    for (std::uint32_t i = first; i < first + count; ++i) grow(cb, centroid[order[i]]);
    const glm::vec3 ext = cb.hi - cb.lo;
    const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    const std::uint32_t half = count / 2;
    std::nth_element(begin, begin + half, end, [&](std::uint32_t l, std::uint32_t r) {
      const float a = centroid[l][axis], b = centroid[r][axis];
      return a < b || (a == b && l < r);
    });
    build(first, half);
    node_first[self] = static_cast<std::uint32_t>(node_first.size());  // right child
    node_count[self] = 0;
    build(first + half, count - half);
  }
};

// The leaf test's copy for this CPU (leaf_test.hpp), picked once where the SPH loops' copy is.
detail::LeafTest leaf_test_for_this_cpu() {
#if defined(XF_FLUID_HAVE_AVX2)
  switch (fluid::simd_level_for(fluid::SimdLevel::best)) {
    case fluid::SimdLevel::avx512:
      return &detail::avx512::leaf_candidates;
    case fluid::SimdLevel::avx2:
      return &detail::avx2::leaf_candidates;
    default:
      break;
  }
#endif
  return &detail::baseline::leaf_candidates;
}
const detail::LeafTest leaf_test = leaf_test_for_this_cpu();
static_assert(FaceCollider::leaf_size == detail::leaf_triangles);

// The triangles of a leaf that may meet `query`, a query box already moved back by the leaf's
// shift. Moving the query instead of the 64 bounds saves their 384 additions; the two differ by
// the rounding of one addition, a hundred-millionth of a metre, far inside the bounds' 10 µm pad,
// so every triangle whose own box meets the query passes either way (and only those get the exact
// tests that decide).
std::uint64_t leaf_candidates(const std::array<const float*, 6>& r, std::uint32_t count, const Box& query) {
  const float lo[3] = {query.lo.x, query.lo.y, query.lo.z}, hi[3] = {query.hi.x, query.hi.y, query.hi.z};
  return leaf_test(r.data(), count, lo, hi);
}

}  // namespace

FaceCollider FaceCollider::build(const FaceMesh& mesh) {
  FaceCollider c;
  c.triangle_count_ = static_cast<std::uint32_t>(mesh.triangles.size());
  c.vertex_count_ = static_cast<std::uint32_t>(mesh.rest_positions.size());
  if (c.triangle_count_ == 0) return c;
  const std::vector<glm::vec3>& rest = mesh.rest_positions;

  // Tree over the rest pose.
  c.order_.resize(c.triangle_count_);
  std::iota(c.order_.begin(), c.order_.end(), 0u);
  std::vector<std::uint32_t> first, count;
  Builder b{std::vector<glm::vec3>(c.triangle_count_), c.order_, first, count};
  for (std::uint32_t t = 0; t < c.triangle_count_; ++t) {
    const auto& k = mesh.triangles[t];
    b.centroid[t] = (rest[k[0]] + rest[k[1]] + rest[k[2]]) / 3.0f;
  }
  b.build(0, c.triangle_count_);
  c.nodes_.resize(first.size());
  for (std::size_t i = 0; i < first.size(); ++i) c.nodes_[i] = {first[i], count[i]};
  c.leaf_corners_.resize(c.triangle_count_);
  for (std::uint32_t j = 0; j < c.triangle_count_; ++j) c.leaf_corners_[j] = mesh.triangles[c.order_[j]];

  // Rest boxes: leaves from their vertices, then parents from children (children come later).
  c.rest_boxes_.resize(c.nodes_.size());
  for (std::vector<float>& bound : c.triangle_rest_bounds_) bound.resize(c.triangle_count_);
  for (std::size_t i = c.nodes_.size(); i-- > 0;) {
    const Node& n = c.nodes_[i];
    if (n.count == 0) {
      c.rest_boxes_[i] = merge(c.rest_boxes_[i + 1], c.rest_boxes_[n.first]);
      continue;
    }
    Box box = point_box(rest[mesh.triangles[c.order_[n.first]][0]]);
    for (std::uint32_t j = n.first; j < n.first + n.count; ++j) {
      const auto& k = mesh.triangles[c.order_[j]];
      Box tb = point_box(rest[k[0]]);
      grow(tb, rest[k[1]]);
      grow(tb, rest[k[2]]);
      box = merge(box, tb);
      for (int a = 0; a < 3; ++a) {
        c.triangle_rest_bounds_[static_cast<std::size_t>(a)][j] = tb.lo[a] - box_pad;
        c.triangle_rest_bounds_[static_cast<std::size_t>(a) + 3][j] = tb.hi[a] + box_pad;
      }
    }
    box.lo -= glm::vec3(box_pad);
    box.hi += glm::vec3(box_pad);
    c.rest_boxes_[i] = box;
  }

  // The leaves each vertex belongs to (CSR), to gather each target's per-leaf shift intervals.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> vertex_leaf;  // (vertex, leaf node)
  vertex_leaf.reserve(std::size_t(c.triangle_count_) * 3);
  for (std::uint32_t i = 0; i < c.nodes_.size(); ++i) {
    const Node& n = c.nodes_[i];
    for (std::uint32_t j = n.first; n.count > 0 && j < n.first + n.count; ++j)
      for (std::uint32_t v : mesh.triangles[c.order_[j]]) vertex_leaf.emplace_back(v, i);
  }
  std::sort(vertex_leaf.begin(), vertex_leaf.end());
  vertex_leaf.erase(std::unique(vertex_leaf.begin(), vertex_leaf.end()), vertex_leaf.end());
  std::vector<std::uint32_t> leaf_offsets(std::size_t(c.vertex_count_) + 1, 0);
  for (const auto& [v, leaf] : vertex_leaf) ++leaf_offsets[std::size_t(v) + 1];
  std::partial_sum(leaf_offsets.begin(), leaf_offsets.end(), leaf_offsets.begin());

  std::vector<std::uint32_t> leaf_vertices(c.nodes_.size(), 0);  // distinct vertices per leaf
  for (const auto& [v, leaf] : vertex_leaf) ++leaf_vertices[leaf];

  // Per target, the interval of its deltas over each leaf it touches — with 0 in it when the
  // target leaves some of the leaf's vertices where they are. (A leaf the jaw carries 4 cm down
  // is translated by that, not grown by it.)
  constexpr std::uint32_t none = 0xffffffffu;
  std::vector<std::uint32_t> slot(c.nodes_.size(), none), moved(c.nodes_.size(), 0);
  c.shift_offsets_.assign(mesh.morph_targets.size() + 1, 0);
  for (std::size_t k = 0; k < mesh.morph_targets.size(); ++k) {
    const MorphTarget& target = mesh.morph_targets[k];
    const auto begin = static_cast<std::uint32_t>(c.shifts_.size());
    for (std::size_t e = 0; e < target.vertices.size() && e < target.position_deltas.size(); ++e) {
      const std::uint32_t v = target.vertices[e];  // ascending, so each (vertex, leaf) once
      if (v >= c.vertex_count_) continue;
      const glm::vec3 d = target.position_deltas[e];
      for (std::uint32_t q = leaf_offsets[v]; q < leaf_offsets[std::size_t(v) + 1]; ++q) {
        const std::uint32_t leaf = vertex_leaf[q].second;
        if (slot[leaf] == none) {
          slot[leaf] = static_cast<std::uint32_t>(c.shifts_.size());
          c.shifts_.push_back({leaf, d, d});
        }
        Shift& s = c.shifts_[slot[leaf]];
        s.lo = glm::min(s.lo, d);
        s.hi = glm::max(s.hi, d);
        ++moved[leaf];
      }
    }
    for (std::uint32_t i = begin; i < c.shifts_.size(); ++i) {
      Shift& s = c.shifts_[i];
      if (moved[s.node] < leaf_vertices[s.node]) {
        s.lo = glm::min(s.lo, glm::vec3(0.0f));
        s.hi = glm::max(s.hi, glm::vec3(0.0f));
      }
      slot[s.node] = none;
      moved[s.node] = 0;
    }
    c.shift_offsets_[k + 1] = static_cast<std::uint32_t>(c.shifts_.size());
  }
  c.reach_.assign(mesh.morph_targets.size(), glm::vec3(0.0f));
  for (std::size_t k = 0; k < mesh.morph_targets.size(); ++k)
    for (std::uint32_t i = c.shift_offsets_[k]; i < c.shift_offsets_[k + 1]; ++i)
      c.reach_[k] = glm::max(c.reach_[k], glm::max(glm::abs(c.shifts_[i].lo), glm::abs(c.shifts_[i].hi)));
  return c;
}

namespace {
// The frame of a pose: `frame_steps` steps across the box every node can reach, and
// `frame_margin` steps beyond each side for the outward rounding (at most two steps per term
// added — the rest box, and one term per morph target — far fewer than the margin). Metres come
// back as origin + steps · step, whose own rounding the one extra step covers while the face's
// coordinates stay within ~100× its size of face-space zero (a face is modelled around it).
constexpr float frame_steps = 60000.0f;
constexpr float frame_margin = 2000.0f;

// A box's corners in steps of the frame, the three axes at once (lane 3 unused): pose() does this
// for a face's ~1,000 leaves and ~1,600 target-leaf intervals every tick its weights change, and
// collide() for each query. floor and ceil without a libm call (baseline x86-64 has no rounding
// instruction), of values first held to ±2^20 (NaN to the low end: far outside the frame either
// way); each lane does the same float and integer operations, so every CPU gets the same steps.
typedef float f4 __attribute__((vector_size(16)));
typedef std::int32_t i4 __attribute__((vector_size(16)));
f4 lanes_of(const glm::vec3& v) { return f4{v.x, v.y, v.z, 0.0f}; }
f4 held4(f4 v) {
  const f4 low = {-1048576.0f, -1048576.0f, -1048576.0f, -1048576.0f}, high = -low;
  return v > low ? (v < high ? v : high) : low;
}
i4 floor4(f4 v) {
  const f4 h = held4(v);
  const i4 i = __builtin_convertvector(h, i4);
  return i + (h < __builtin_convertvector(i, f4));  // a true lane is −1
}
i4 ceil4(f4 v) {
  const f4 h = held4(v);
  const i4 i = __builtin_convertvector(h, i4);
  return i - (h > __builtin_convertvector(i, f4));
}
i4 clamp4(i4 s) {  // to the 16-bit steps
  const i4 zero = {0, 0, 0, 0}, top = {65535, 65535, 65535, 65535};
  return s < zero ? zero : (top < s ? top : s);
}
i4 steps_of(const std::array<std::uint16_t, 3>& s) { return i4{s[0], s[1], s[2], 0}; }
void store_steps(std::array<std::uint16_t, 3>& to, i4 s) {
  for (int a = 0; a < 3; ++a) to[static_cast<std::size_t>(a)] = static_cast<std::uint16_t>(s[a]);
}
// A point as the low / high corner of a box in steps of the frame, rounded outwards by one step
// more than the arithmetic could be off (the product's rounding is a few millionths of a step).
i4 lower_steps(const PosedBoxes& f, const glm::vec3& v) {
  const i4 one = {1, 1, 1, 1};
  return clamp4(floor4((lanes_of(v) - lanes_of(f.origin)) * lanes_of(f.inv_step)) - one);
}
i4 upper_steps(const PosedBoxes& f, const glm::vec3& v) {
  const i4 one = {1, 1, 1, 1};
  return clamp4(ceil4((lanes_of(v) - lanes_of(f.origin)) * lanes_of(f.inv_step)) + one);
}
}  // namespace

void FaceCollider::pose(const std::vector<float>& weights, PosedBoxes& boxes) const {
  boxes.nodes.resize(nodes_.size());
  boxes.unbounded = false;
  if (nodes_.empty()) return;
  const std::size_t targets = std::min(weights.size(), shift_offsets_.empty() ? 0 : shift_offsets_.size() - 1);
  auto active = [&](std::size_t k) {
    return weights[k] != 0.0f && std::isfinite(weights[k]);
  };  // as apply_morph_targets
  // The frame: the rest pose's root box grown by every active target's reach.
  glm::vec3 grow(0.0f);
  for (std::size_t k = 0; k < targets; ++k)
    if (active(k)) grow += std::abs(weights[k]) * reach_[k];
  const glm::vec3 lo = rest_boxes_[0].lo - grow, extent = rest_boxes_[0].hi + grow - lo;
  for (int a = 0; a < 3; ++a) {
    boxes.step[a] = std::max(extent[a], 1.0e-6f) / frame_steps;
    boxes.inv_step[a] = 1.0f / boxes.step[a];
    boxes.origin[a] = lo[a] - frame_margin * boxes.step[a];
  }
  const bool finite = std::isfinite(boxes.origin.x + boxes.origin.y + boxes.origin.z) &&
                      std::isfinite(boxes.inv_step.x + boxes.inv_step.y + boxes.inv_step.z) &&
                      boxes.inv_step.x > 0.0f && boxes.inv_step.y > 0.0f && boxes.inv_step.z > 0.0f;
  if (!finite) {
    boxes.unbounded = true;
    return;
  }
  // Leaves (the parents are their unions, below).
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].count == 0) continue;
    store_steps(boxes.nodes[i].lo, lower_steps(boxes, rest_boxes_[i].lo));
    store_steps(boxes.nodes[i].hi, upper_steps(boxes, rest_boxes_[i].hi));
  }
  const f4 inv_step = lanes_of(boxes.inv_step);
  const i4 one = {1, 1, 1, 1};
  // Each active target moves its leaves by its interval times the weight, in whole steps outwards.
  for (std::size_t k = 0; k < targets; ++k) {
    if (!active(k)) continue;
    const f4 w = {weights[k], weights[k], weights[k], weights[k]};
    for (std::uint32_t i = shift_offsets_[k]; i < shift_offsets_[k + 1]; ++i) {
      const Shift& s = shifts_[i];
      const f4 a = w * lanes_of(s.lo), b = w * lanes_of(s.hi);
      const f4 least = b < a ? b : a, most = a < b ? b : a;  // std::min, std::max
      PosedBoxes::Node& node = boxes.nodes[s.node];
      store_steps(node.lo, clamp4(steps_of(node.lo) + (floor4(least * inv_step) - one)));
      store_steps(node.hi, clamp4(steps_of(node.hi) + (ceil4(most * inv_step) + one)));
    }
  }
  for (std::size_t i = nodes_.size(); i-- > 0;)
    if (nodes_[i].count == 0) {
      const PosedBoxes::Node &l = boxes.nodes[i + 1], &r = boxes.nodes[nodes_[i].first];
      for (int c = 0; c < 3; ++c) {
        boxes.nodes[i].lo[c] = std::min(l.lo[c], r.lo[c]);
        boxes.nodes[i].hi[c] = std::max(l.hi[c], r.hi[c]);
      }
    }
}

Contact FaceCollider::collide(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, const PosedBoxes& boxes,
                              glm::vec3 from, glm::vec3 to, float guard) const {
  Contact out;
  // The tree holds the corners of the mesh it was built for; another mesh gets no contact.
  if (nodes_.empty() || boxes.nodes.size() != nodes_.size() || positions.size() != vertex_count_ ||
      mesh.triangles.size() != triangle_count_)
    return out;
  const Box query{glm::min(from, to) - glm::vec3(guard), glm::max(from, to) + glm::vec3(guard)};
  // The query in the frame's steps, rounded outwards like the boxes.
  PosedBoxes::Node in_steps{{0, 0, 0}, {65535, 65535, 65535}};  // everything, when unbounded
  if (!boxes.unbounded) {
    store_steps(in_steps.lo, lower_steps(boxes, query.lo));
    store_steps(in_steps.hi, upper_steps(boxes, query.hi));
  }
  auto node_meets_query = [&](std::uint32_t i) {
    if (boxes.unbounded) return true;
    const PosedBoxes::Node &b = boxes.nodes[i], &q = in_steps;
    return b.lo[0] <= q.hi[0] && q.lo[0] <= b.hi[0] && b.lo[1] <= q.hi[1] && q.lo[1] <= b.hi[1] && b.lo[2] <= q.hi[2] &&
           q.lo[2] <= b.hi[2];
  };
  const glm::vec3 dir = to - from;

  float best_t = 2.0f;
  std::uint32_t hit_triangle = 0;
  glm::vec2 hit_bc(0.0f);
  bool exited = false;  // crossed a triangle from behind: it was inside and left
  // Nearest triangle to each end point within `guard`, and whether the point is behind it.
  struct Nearest {
    float d2;
    std::uint32_t triangle = 0;
    glm::vec2 bc{0.0f};
    bool behind = false;
  };
  Nearest near_to{guard * guard}, near_from{guard * guard};
  auto nearest = [&](Nearest& n, const glm::vec3& p, std::uint32_t t, const glm::vec3& a, const glm::vec3& b,
                     const glm::vec3& c, const glm::vec3& normal) {
    const glm::vec2 bc = closest_barycentric(a, b, c, p);
    const glm::vec3 q = a * (1.0f - bc.x - bc.y) + b * bc.x + c * bc.y;
    const float d2 = glm::dot(p - q, p - q);
    if (!(d2 < n.d2)) return;
    n = {d2, t, bc, glm::dot(p - q, normal) < 0.0f};
  };

  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t i = stack[--top];
    if (!node_meets_query(i)) continue;
    const Node& node = nodes_[i];
    if (node.count == 0) {
      if (top + 2 > 64) continue;  // cannot happen for a balanced tree of < 2^60 leaves
      stack[top++] = node.first;   // right, then left on top: left first
      stack[top++] = i + 1;
      continue;
    }
    // The leaf's shift this tick (posed − rest) bounds every one of its triangles' moves too:
    // which of its triangles may meet the query, tested against the query moved back by it.
    const Box posed = node_box(boxes, i);
    const glm::vec3 shift_lo = posed.lo - rest_boxes_[i].lo, shift_hi = posed.hi - rest_boxes_[i].hi;
    const std::uint32_t f = node.first;
    const std::array<const float*, 6> r = {triangle_rest_bounds_[0].data() + f, triangle_rest_bounds_[1].data() + f,
                                           triangle_rest_bounds_[2].data() + f, triangle_rest_bounds_[3].data() + f,
                                           triangle_rest_bounds_[4].data() + f, triangle_rest_bounds_[5].data() + f};
    std::uint64_t candidates = boxes.unbounded
                                   ? (node.count == 64 ? ~0ull : (1ull << node.count) - 1)
                                   : leaf_candidates(r, node.count, Box{query.lo - shift_hi, query.hi - shift_lo});
    for (; candidates != 0; candidates &= candidates - 1) {
      const std::uint32_t j = node.first + static_cast<std::uint32_t>(std::countr_zero(candidates));
      const auto& k = leaf_corners_[j];
      const glm::vec3 &a = positions[k[0]], &b = positions[k[1]], &c = positions[k[2]];  // references: see surface.hpp
      const Box tb{glm::min(glm::min(a, b), c), glm::max(glm::max(a, b), c)};
      if (!overlaps(tb, query)) continue;
      const glm::vec3 e1 = b - a, e2 = c - a;
      // Möller–Trumbore. det = −dir · (e1 × e2): positive when the path enters the front side.
      const glm::vec3 pvec = glm::cross(dir, e2);
      const float det = glm::dot(e1, pvec);
      if (det != 0.0f) {
        const float inv = 1.0f / det;
        const glm::vec3 s = from - a;
        const float u = glm::dot(s, pvec) * inv;
        if (u >= -barycentric_slack && u <= 1.0f + barycentric_slack) {
          const glm::vec3 qvec = glm::cross(s, e1);
          const float v = glm::dot(dir, qvec) * inv;
          const float t_hit = glm::dot(e2, qvec) * inv;
          if (v >= -barycentric_slack && u + v <= 1.0f + barycentric_slack && t_hit >= 0.0f && t_hit <= 1.0f) {
            if (det < 0.0f) {
              exited = true;
            } else if (t_hit < best_t) {
              best_t = t_hit;
              hit_triangle = order_[j];
              hit_bc = {u, v};
            }
          }
        }
      }
      const glm::vec3 normal = glm::cross(e1, e2);
      const Box near_box{tb.lo - glm::vec3(guard), tb.hi + glm::vec3(guard)};
      if (overlaps(point_box(to), near_box)) nearest(near_to, to, order_[j], a, b, c, normal);
      if (overlaps(point_box(from), near_box)) nearest(near_from, from, order_[j], a, b, c, normal);
    }
  }

  if (best_t <= 1.0f) {
    out.kind = Contact::Kind::crossed;
    out.triangle = hit_triangle;
    glm::vec2 bc = glm::max(hit_bc, glm::vec2(0.0f));  // the slack may put it a hair outside
    if (bc.x + bc.y > 1.0f) bc /= bc.x + bc.y;
    out.barycentric = bc;
    return out;
  }
  if (exited) return out;
  for (const Nearest* n : {&near_to, &near_from}) {
    if (!n->behind) continue;
    out.kind = Contact::Kind::inside;
    out.triangle = n->triangle;
    out.barycentric = n->bc;
    out.depth = std::sqrt(n->d2);
    return out;
  }
  return out;
}

float FaceCollider::lowest_along(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, const PosedBoxes& boxes,
                                 glm::vec3 down) const {
  float lowest = -std::numeric_limits<float>::infinity();
  auto leaf = [&](const Node& node) {
    for (std::uint32_t j = node.first; j < node.first + node.count; ++j)
      for (const std::uint32_t v : leaf_corners_[j]) lowest = std::max(lowest, glm::dot(positions[v], down));
  };
  // Without a tree for these positions (no triangles, another mesh's vertices): every vertex.
  auto every_vertex = [&] {
    for (const glm::vec3& p : positions) lowest = std::max(lowest, glm::dot(p, down));
    return lowest;
  };
  if (nodes_.empty() || positions.size() != vertex_count_ || mesh.triangles.size() != triangle_count_)
    return every_vertex();
  if (boxes.unbounded || boxes.nodes.size() != nodes_.size()) {  // no boxes to prune with: every leaf
    for (const Node& node : nodes_)
      if (node.count > 0) leaf(node);
    return lowest;
  }
  // How low a node's box reaches: its corner furthest along `down`. The boxes hold their triangles
  // with at least a step (micrometres) to spare, far more than the rounding of these dot products.
  auto reach = [&](std::uint32_t i) {
    const Box b = node_box(boxes, i);
    float r = 0.0f;
    for (int a = 0; a < 3; ++a) r += std::max(b.lo[a] * down[a], b.hi[a] * down[a]);
    return r;
  };
  std::pair<std::uint32_t, float> stack[64];  // node, its reach
  int top = 0;
  stack[top++] = {0u, reach(0)};
  while (top > 0) {
    const auto [i, r] = stack[--top];
    if (r < lowest) continue;  // nothing in it lies lower than what was found
    const Node& node = nodes_[i];
    if (node.count > 0) {
      leaf(node);
      continue;
    }
    // Cannot happen for a balanced tree of < 2^60 leaves; skipping a subtree would give a wrong
    // answer here (not only a slower one), so the whole face is read instead.
    if (top + 2 > 64) {
      lowest = -std::numeric_limits<float>::infinity();
      return every_vertex();
    }
    std::pair<std::uint32_t, float> left{i + 1, reach(i + 1)}, right{node.first, reach(node.first)};
    if (left.second > right.second) std::swap(left, right);
    stack[top++] = left;  // the child reaching lower on top: searched first, so that more is pruned
    stack[top++] = right;
  }
  return lowest;
}

Box FaceCollider::node_box(const PosedBoxes& boxes, std::size_t node) const {
  if (boxes.unbounded || node >= boxes.nodes.size()) {
    constexpr float inf = std::numeric_limits<float>::infinity();
    return {glm::vec3(-inf), glm::vec3(inf)};
  }
  Box b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = boxes.origin[a] + static_cast<float>(boxes.nodes[node].lo[a]) * boxes.step[a];
    b.hi[a] = boxes.origin[a] + static_cast<float>(boxes.nodes[node].hi[a]) * boxes.step[a];
  }
  return b;
}

std::span<const std::uint32_t> FaceCollider::leaf_triangles(std::size_t node) const {
  if (node >= nodes_.size() || nodes_[node].count == 0) return {};
  return std::span<const std::uint32_t>(order_).subspan(nodes_[node].first, nodes_[node].count);
}

std::size_t FaceCollider::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + rest_boxes_.capacity() * sizeof(Box) +
         order_.capacity() * sizeof(std::uint32_t) + leaf_corners_.capacity() * sizeof(leaf_corners_[0]) +
         triangle_rest_bounds_[0].capacity() * 6 * sizeof(float) + shift_offsets_.capacity() * sizeof(std::uint32_t) +
         shifts_.capacity() * sizeof(Shift) + reach_.capacity() * sizeof(glm::vec3);
}

}  // namespace xf::surface
