// Face regions on any rig. Three sources, in order: a sidecar JSON beside the asset; the 68
// multi-PIE landmarks some assets carry (ICT does, in mesh.extras); and automatic derivation from
// ARKit-named morph targets plus geometry. Both derived routes first find the same anchors (eye
// corners and lid contours, brow line, nose, mouth, chin, jaw line); the lids, brows, cheeks and
// jaw line of the automatic route are then what the rig's own targets move (eyeBlink, eyeSquint,
// browInnerUp/browOuterUp, cheekSquint, jawOpen), while the landmark route draws them from the
// landmark contours. The remaining regions are drawn from the anchors the same way for both.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <numeric>
#include <xf/assets/regions.hpp>
#include <xf/assets/rig.hpp>
#include <xf/math/smoothstep.hpp>

#include "build.hpp"
#include "detail.hpp"

namespace xf::detail {
namespace {

using nlohmann::json;
constexpr int L = 0, R = 1;  // sides: character's left (+X), right (-X)

float segment_distance(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b) {
  const glm::vec3 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + t * ab));
}

float polyline_distance(const glm::vec3& p, const std::vector<glm::vec3>& line) {
  if (line.size() == 1) return glm::length(p - line[0]);
  float d = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) d = std::min(d, segment_distance(p, line[i], line[i + 1]));
  return d;
}

// y of a polyline running along x (either direction) at x, clamped to its ends. Lid contours and
// brow lines run from the inner end outwards, so they are monotonic in x.
float polyline_y_at(const std::vector<glm::vec3>& line, float x) {
  const bool rising = line.front().x <= line.back().x;
  const std::size_t n = line.size();
  auto at = [&](std::size_t i) -> const glm::vec3& { return rising ? line[i] : line[n - 1 - i]; };
  if (x <= at(0).x) return at(0).y;
  if (x >= at(n - 1).x) return at(n - 1).y;
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (x <= at(i + 1).x) {
      const float dx = at(i + 1).x - at(i).x;
      const float t = dx > 0.0f ? (x - at(i).x) / dx : 0.0f;
      return at(i).y + t * (at(i + 1).y - at(i).y);
    }
  return at(n - 1).y;
}

struct Eye {
  glm::vec3 inner{0.0f}, outer{0.0f}, centre{0.0f};
  std::vector<glm::vec3> upper, lower;  // lid contours, inner corner to outer corner
  float width = 0.0f;
};

struct Anchors {
  float mid_x = 0.0f;
  std::array<Eye, 2> eye;
  std::array<std::vector<glm::vec3>, 2> brow;  // inner to outer
  glm::vec3 bridge{0.0f}, tip{0.0f}, subnasale{0.0f};
  float nostril_half_width = 0.0f;
  std::array<glm::vec3, 2> mouth_corner{};
  float stomion_y = 0.0f, lower_lip_y = 0.0f;
  glm::vec3 chin{0.0f};
  std::vector<glm::vec3> jaw;  // right to left along the lower jaw
  float scale = 0.0f;          // mean eye width: every distance below is a multiple of it
};

// Vertices regions may use: skin, facing outwards (the ICT face mesh continues into the mouth and
// behind the lids, where normals point inwards).
struct Surface {
  const FaceMesh& mesh;
  std::vector<std::uint32_t> verts;
  glm::vec3 centre{0.0f};
};

Surface outward_skin(const FaceMesh& mesh) {
  Surface s{mesh, {}, {}};
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  std::vector<std::uint32_t> skin;
  for (const FacePrimitive& p : mesh.primitives) {
    if (p.material != MaterialClass::skin) continue;
    for (std::uint32_t v = p.first_vertex; v < p.first_vertex + p.vertex_count; ++v) {
      skin.push_back(v);
      lo = glm::min(lo, mesh.rest_positions[v]);
      hi = glm::max(hi, mesh.rest_positions[v]);
    }
  }
  s.centre = 0.5f * (lo + hi);
  // The head's centre sits behind the face: take it a quarter depth back so lips and nose, which
  // stand far forward, still count as facing out.
  s.centre.z = lo.z + 0.35f * (hi.z - lo.z);
  for (std::uint32_t v : skin)
    if (glm::dot(mesh.rest_normals[v], mesh.rest_positions[v] - s.centre) > 0.0f) s.verts.push_back(v);
  std::sort(s.verts.begin(), s.verts.end());
  return s;
}

FaceRegion make_region(std::string_view name, RegionSource src, const Surface& s,
                       const std::function<float(std::uint32_t)>& weight) {
  FaceRegion r;
  r.name = std::string(name);
  r.source = src;
  for (std::uint32_t v : s.verts) {
    const float w = weight(v);
    if (w > 0.0f && std::isfinite(w)) {
      r.vertices.push_back(v);
      r.weights.push_back(std::min(w, 1.0f));
    }
  }
  return r;
}

// Soft "inside" along one coordinate: 1 well inside [lo, hi], 0 outside, smooth over `soft`.
float inside(float x, float lo, float hi, float soft) {
  return smoothstep(lo - soft, lo + soft, x) * (1.0f - smoothstep(hi - soft, hi + soft, x));
}
float near(float d, float r) { return 1.0f - smoothstep(0.5f * r, r, d); }

int side_of(const Anchors& a, const glm::vec3& p) { return p.x >= a.mid_x ? L : R; }
float lateral(const Anchors& a, const glm::vec3& p) { return std::abs(p.x - a.mid_x); }

// ---- regions both routes draw from anchors ---------------------------------------------------

void anchor_regions(const Anchors& a, const Surface& s, RegionSource src, std::vector<FaceRegion>& out,
                    bool lids_and_brows) {
  const auto& P = s.mesh.rest_positions;
  const auto& N = s.mesh.rest_normals;
  const float W = a.scale;
  const std::array<std::string_view, 2> corner{region_names::inner_eye_corner_left,
                                               region_names::inner_eye_corner_right};
  const std::array<std::string_view, 2> margin{region_names::lower_lid_margin_left,
                                               region_names::lower_lid_margin_right};
  const std::array<std::string_view, 2> upper{region_names::upper_lid_left, region_names::upper_lid_right};
  const std::array<std::string_view, 2> lower{region_names::lower_lid_left, region_names::lower_lid_right};
  const std::array<std::string_view, 2> brow{region_names::brow_left, region_names::brow_right};
  const std::array<std::string_view, 2> cheek{region_names::cheek_left, region_names::cheek_right};
  for (int sd : {L, R}) {
    const Eye& e = a.eye[static_cast<std::size_t>(sd)];
    out.push_back(make_region(corner[static_cast<std::size_t>(sd)], src, s,
                              [&](std::uint32_t v) { return near(glm::length(P[v] - e.inner), 0.22f * W); }));
    out.push_back(make_region(margin[static_cast<std::size_t>(sd)], src, s,
                              [&](std::uint32_t v) { return near(polyline_distance(P[v], e.lower), 0.14f * W); }));
    if (!lids_and_brows) continue;
    const float xin = std::min(lateral(a, e.inner), lateral(a, e.outer)),
                xout = std::max(lateral(a, e.inner), lateral(a, e.outer));
    const auto& bl = a.brow[static_cast<std::size_t>(sd)];
    out.push_back(make_region(upper[static_cast<std::size_t>(sd)], src, s, [&](std::uint32_t v) {
      if (side_of(a, P[v]) != sd || glm::length(P[v] - e.centre) > 1.0f * W) return 0.0f;
      const float y0 = polyline_y_at(e.upper, P[v].x);
      const float ytop = std::min(y0 + 0.35f * W, polyline_y_at(bl, P[v].x) - 0.2f * W);
      return inside(lateral(a, P[v]), xin, xout, 0.08f * W) * inside(P[v].y, y0, ytop, 0.05f * W);
    }));
    out.push_back(make_region(lower[static_cast<std::size_t>(sd)], src, s, [&](std::uint32_t v) {
      if (side_of(a, P[v]) != sd || glm::length(P[v] - e.centre) > 1.0f * W) return 0.0f;
      const float y0 = polyline_y_at(e.lower, P[v].x);
      return inside(lateral(a, P[v]), xin, xout, 0.1f * W) * inside(P[v].y, y0 - 0.4f * W, y0, 0.05f * W);
    }));
    out.push_back(make_region(brow[static_cast<std::size_t>(sd)], src, s, [&](std::uint32_t v) {
      if (side_of(a, P[v]) != sd) return 0.0f;
      return near(polyline_distance(P[v], bl), 0.45f * W);
    }));
    out.push_back(make_region(cheek[static_cast<std::size_t>(sd)], src, s, [&](std::uint32_t v) {
      if (side_of(a, P[v]) != sd || N[v].z < 0.2f) return 0.0f;
      const float x = lateral(a, P[v]);
      const float ytop = polyline_y_at(e.lower, P[v].x) - 0.35f * W;
      const float ybot = a.mouth_corner[static_cast<std::size_t>(sd)].y - 0.6f * W;
      return inside(x, a.nostril_half_width + 0.2f * W, xout + 0.5f * W, 0.1f * W) *
             inside(P[v].y, ybot, ytop, 0.1f * W);
    }));
  }
  // Forehead: the skin above the brow band, up to the top of the front of the head.
  const float brow_top = std::max(
      a.brow[L].empty()
          ? 0.0f
          : std::max_element(a.brow[L].begin(), a.brow[L].end(), [](auto& p, auto& q) { return p.y < q.y; })->y,
      a.brow[R].empty() ? 0.0f : std::max_element(a.brow[R].begin(), a.brow[R].end(), [](auto& p, auto& q) {
                                   return p.y < q.y;
                                 })->y);
  const float inner_x = 0.5f * (lateral(a, a.brow[L].front()) + lateral(a, a.brow[R].front()));
  const float outer_x = 0.5f * (lateral(a, a.brow[L].back()) + lateral(a, a.brow[R].back()));
  auto forehead = [&](std::uint32_t v) {
    if (N[v].z < 0.3f) return 0.0f;
    const int sd = side_of(a, P[v]);
    const float yb = polyline_y_at(a.brow[static_cast<std::size_t>(sd)], P[v].x) + 0.35f * W;
    const float x = lateral(a, P[v]);
    return inside(P[v].y, yb, brow_top + 2.2f * W, 0.1f * W) *
           (1.0f - smoothstep(outer_x - 0.1f * W, outer_x + 0.1f * W, x));
  };
  out.push_back(make_region(region_names::forehead_middle, src, s, [&](std::uint32_t v) {
    return forehead(v) * (1.0f - smoothstep(inner_x - 0.1f * W, inner_x + 0.1f * W, lateral(a, P[v])));
  }));
  for (int sd : {L, R})
    out.push_back(
        make_region(sd == L ? region_names::forehead_left : region_names::forehead_right, src, s, [&](std::uint32_t v) {
          if (side_of(a, P[v]) != sd) return 0.0f;
          return forehead(v) * smoothstep(inner_x - 0.1f * W, inner_x + 0.1f * W, lateral(a, P[v]));
        }));
  out.push_back(make_region(region_names::nose, src, s, [&](std::uint32_t v) {
    if (P[v].z < a.eye[L].inner.z - 0.05f * W) return 0.0f;
    const float t = std::clamp((a.bridge.y - P[v].y) / std::max(a.bridge.y - a.subnasale.y, 1e-6f), 0.0f, 1.0f);
    const float hw = (1.0f - t) * 0.3f * W + t * (a.nostril_half_width + 0.1f * W);
    return inside(P[v].y, a.subnasale.y, a.bridge.y, 0.05f * W) *
           (1.0f - smoothstep(hw - 0.08f * W, hw + 0.08f * W, lateral(a, P[v])));
  }));
  const float mouth_hw = 0.5f * (lateral(a, a.mouth_corner[L]) + lateral(a, a.mouth_corner[R]));
  const float mouth_z = 0.5f * (a.mouth_corner[L].z + a.mouth_corner[R].z);
  out.push_back(make_region(region_names::upper_lip, src, s, [&](std::uint32_t v) {
    if (P[v].z < mouth_z - 0.15f * W) return 0.0f;
    return inside(P[v].y, a.stomion_y, a.subnasale.y, 0.05f * W) *
           (1.0f - smoothstep(mouth_hw - 0.1f * W, mouth_hw + 0.1f * W, lateral(a, P[v])));
  }));
  out.push_back(make_region(region_names::chin, src, s, [&](std::uint32_t v) {
    if (P[v].z < a.chin.z - 0.6f * W) return 0.0f;
    return inside(P[v].y, a.chin.y - 0.2f * W, a.lower_lip_y, 0.08f * W) *
           (1.0f - smoothstep(0.8f * mouth_hw - 0.1f * W, 0.8f * mouth_hw + 0.1f * W, lateral(a, P[v])));
  }));
  if (lids_and_brows)
    out.push_back(make_region(region_names::jaw_line, src, s,
                              [&](std::uint32_t v) { return near(polyline_distance(P[v], a.jaw), 0.4f * W); }));
}

// ---- landmarks -------------------------------------------------------------------------------

std::optional<Anchors> anchors_from_landmarks(const FaceMesh& mesh) {
  if (mesh.landmarks.size() != 68) return std::nullopt;
  auto p = [&](int i) { return mesh.rest_positions[mesh.landmarks[static_cast<std::size_t>(i)]]; };
  auto pts = [&](std::initializer_list<int> ids) {
    std::vector<glm::vec3> v;
    for (int i : ids) v.push_back(p(i));
    return v;
  };
  Anchors a;
  a.mid_x = (p(27).x + p(28).x + p(29).x + p(30).x + p(33).x + p(8).x) / 6.0f;
  // multi-PIE numbering is from the subject's right: 36-41 right eye (36 outer), 42-47 left eye.
  const bool left_is_high = p(45).x > p(36).x;
  const int l = left_is_high ? L : R, r = left_is_high ? R : L;
  a.eye[static_cast<std::size_t>(l)] =
      Eye{p(42), p(45), glm::vec3(0.0f), pts({42, 43, 44, 45}), pts({42, 47, 46, 45}), 0.0f};
  a.eye[static_cast<std::size_t>(r)] =
      Eye{p(39), p(36), glm::vec3(0.0f), pts({39, 38, 37, 36}), pts({39, 40, 41, 36}), 0.0f};
  a.brow[static_cast<std::size_t>(l)] = pts({22, 23, 24, 25, 26});
  a.brow[static_cast<std::size_t>(r)] = pts({21, 20, 19, 18, 17});
  for (Eye& e : a.eye) {
    e.width = glm::length(e.outer - e.inner);
    glm::vec3 c(0.0f);
    for (auto& q : e.upper) c += q;
    for (auto& q : e.lower) c += q;
    e.centre = c / static_cast<float>(e.upper.size() + e.lower.size());
  }
  a.scale = 0.5f * (a.eye[0].width + a.eye[1].width);
  a.bridge = p(27);
  a.tip = p(30);
  a.subnasale = p(33);
  a.nostril_half_width = 0.5f * std::abs(p(35).x - p(31).x);
  a.mouth_corner[static_cast<std::size_t>(l)] = p(54);
  a.mouth_corner[static_cast<std::size_t>(r)] = p(48);
  a.stomion_y = (p(61).y + p(62).y + p(63).y + p(65).y + p(66).y + p(67).y) / 6.0f;
  a.lower_lip_y = p(57).y;
  a.chin = p(8);
  a.jaw = pts({4, 5, 6, 7, 8, 9, 10, 11, 12});  // the lower jaw, from below one ear-ward corner to the other
  if (!(a.scale > 0.0f)) return std::nullopt;
  return a;
}

// ---- automatic -------------------------------------------------------------------------------

struct Moved {
  std::vector<float> magnitude;  // per vertex, 0 where the target does not move it
  float max = 0.0f;              // over outward skin
};

Moved moved_by(const FaceMesh& mesh, const Surface& s, const std::vector<std::string>& names,
               std::initializer_list<std::pair<std::string_view, Side>> targets) {
  Moved m;
  m.magnitude.assign(mesh.rest_positions.size(), 0.0f);
  for (auto [base, side] : targets) {
    const auto t = find_target(names, base, side);
    if (!t) continue;
    const MorphTarget& mt = mesh.morph_targets[*t];
    for (std::size_t k = 0; k < mt.vertices.size(); ++k)
      m.magnitude[mt.vertices[k]] += glm::length(mt.position_deltas[k]);
  }
  for (std::uint32_t v : s.verts) m.max = std::max(m.max, m.magnitude[v]);
  return m;
}

// Automatic anchors need these targets (either side spelling): the ARKit names.
bool has_targets(const std::vector<std::string>& names, std::initializer_list<std::pair<std::string_view, Side>> t) {
  return std::all_of(t.begin(), t.end(), [&](auto& q) { return find_target(names, q.first, q.second).has_value(); });
}

std::optional<Anchors> anchors_automatic(const FaceMesh& mesh, const Surface& s, const std::vector<std::string>& names,
                                         std::vector<std::string>& warnings) {
  if (!has_targets(names, {{"eyeBlink", Side::left},
                           {"eyeBlink", Side::right},
                           {"browInnerUp", Side::none},
                           {"browOuterUp", Side::left},
                           {"browOuterUp", Side::right},
                           {"mouthSmile", Side::left},
                           {"mouthSmile", Side::right},
                           {"jawOpen", Side::none}})) {
    warnings.push_back(
        "automatic regions need ARKit-style eyeBlink, browInnerUp, browOuterUp, mouthSmile and jawOpen targets; none "
        "derived");
    return std::nullopt;
  }
  const auto& P = mesh.rest_positions;
  const auto& N = mesh.rest_normals;
  Anchors a;
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (std::uint32_t v : s.verts) {
    lo = glm::min(lo, P[v]);
    hi = glm::max(hi, P[v]);
  }
  a.mid_x = 0.5f * (lo.x + hi.x);
  for (int sd : {L, R}) {
    const Side side = sd == L ? Side::left : Side::right;
    const Moved blink = moved_by(mesh, s, names, {{"eyeBlink", side}});
    // The upper-lid margin moves furthest when the eye closes; where it lands is the lower lid.
    std::vector<std::uint32_t> lid;
    for (std::uint32_t v : s.verts)
      if (blink.magnitude[v] >= 0.3f * blink.max && side_of(a, P[v]) == sd) lid.push_back(v);
    if (lid.empty() || !(blink.max > 0.0f)) return std::nullopt;
    const auto t = *find_target(names, "eyeBlink", side);
    const MorphTarget& mt = mesh.morph_targets[t];
    glm::vec3 margin(0.0f), closed(0.0f);
    float wsum = 0.0f;
    for (std::size_t k = 0; k < mt.vertices.size(); ++k) {
      const std::uint32_t v = mt.vertices[k];
      const float m = blink.magnitude[v];
      if (m < 0.8f * blink.max || side_of(a, P[v]) != sd || !std::binary_search(s.verts.begin(), s.verts.end(), v))
        continue;
      margin += m * P[v];
      closed += m * (P[v] + mt.position_deltas[k]);
      wsum += m;
    }
    if (!(wsum > 0.0f)) return std::nullopt;  // the target moves the other side: not an ARKit blink
    margin /= wsum;
    closed /= wsum;
    auto by_lateral = [&](std::uint32_t x, std::uint32_t y) { return lateral(a, P[x]) < lateral(a, P[y]); };
    const glm::vec3 in_pt = P[*std::min_element(lid.begin(), lid.end(), by_lateral)];
    const glm::vec3 out_pt = P[*std::max_element(lid.begin(), lid.end(), by_lateral)];
    // The corners sit near where the lids meet, a little above the closed line.
    const float corner_y = closed.y + 0.25f * (margin.y - closed.y);
    Eye& e = a.eye[static_cast<std::size_t>(sd)];
    e.inner = glm::vec3(in_pt.x, corner_y, in_pt.z);
    e.outer = glm::vec3(out_pt.x, corner_y, out_pt.z);
    e.upper = {e.inner, margin, e.outer};
    e.lower = {e.inner, glm::vec3(margin.x, closed.y, closed.z), e.outer};
    e.width = glm::length(e.outer - e.inner);
    e.centre = glm::vec3(margin.x, corner_y, 0.5f * (margin.z + closed.z));

    // Brow line: what browInnerUp / browOuterUp move most, averaged in five columns.
    const Moved br = moved_by(mesh, s, names, {{"browInnerUp", side}, {"browOuterUp", side}});
    std::array<glm::vec3, 5> sum{};
    std::array<float, 5> ws{};
    float x0 = std::numeric_limits<float>::max(), x1 = 0.0f;
    for (std::uint32_t v : s.verts)
      if (side_of(a, P[v]) == sd && br.magnitude[v] >= 0.5f * br.max) {
        x0 = std::min(x0, lateral(a, P[v]));
        x1 = std::max(x1, lateral(a, P[v]));
      }
    for (std::uint32_t v : s.verts) {
      if (side_of(a, P[v]) != sd || br.magnitude[v] < 0.5f * br.max) continue;
      const auto bin =
          static_cast<std::size_t>(std::clamp((lateral(a, P[v]) - x0) / std::max(x1 - x0, 1e-6f) * 5.0f, 0.0f, 4.0f));
      sum[bin] += br.magnitude[v] * P[v];
      ws[bin] += br.magnitude[v];
    }
    a.brow[static_cast<std::size_t>(sd)].clear();
    for (std::size_t b = 0; b < 5; ++b)
      if (ws[b] > 0.0f) a.brow[static_cast<std::size_t>(sd)].push_back(sum[b] / ws[b]);
    if (a.brow[static_cast<std::size_t>(sd)].empty()) return std::nullopt;

    // Mouth corner: where mouthSmile pulls hardest.
    const Moved smile = moved_by(mesh, s, names, {{"mouthSmile", side}});
    std::uint32_t best = s.verts.front();
    for (std::uint32_t v : s.verts)
      if (side_of(a, P[v]) == sd && smile.magnitude[v] > smile.magnitude[best]) best = v;
    a.mouth_corner[static_cast<std::size_t>(sd)] = P[best];
  }
  a.scale = 0.5f * (a.eye[0].width + a.eye[1].width);
  const float W = a.scale;
  if (!(W > 0.0f)) return std::nullopt;

  // Midline profile: front-facing vertices near x = mid. The nose tip is the most forward of them
  // between mouth and eyes; only vertices within reach of the tip's depth count as the front of the
  // face (the mouth and nostrils continue inwards).
  const Moved jaw = moved_by(mesh, s, names, {{"jawOpen", Side::none}});
  const float eye_y = 0.5f * (a.eye[0].centre.y + a.eye[1].centre.y);
  const float mouth_y = 0.5f * (a.mouth_corner[0].y + a.mouth_corner[1].y);
  std::vector<std::uint32_t> mid;
  for (std::uint32_t v : s.verts)
    if (lateral(a, P[v]) < 0.08f * W && N[v].z > 0.0f) mid.push_back(v);
  std::uint32_t tip = 0;
  bool found_tip = false;
  for (std::uint32_t v : mid)
    if (P[v].y < eye_y && P[v].y > mouth_y && (!found_tip || P[v].z > P[tip].z)) {
      tip = v;
      found_tip = true;
    }
  if (!found_tip) return std::nullopt;
  a.tip = P[tip];
  std::erase_if(mid, [&](std::uint32_t v) { return P[v].z < a.tip.z - 1.3f * W; });
  std::sort(mid.begin(), mid.end(), [&](std::uint32_t x, std::uint32_t y) { return P[x].y > P[y].y; });
  // Stomion: on the midline, where jawOpen goes from barely moving (upper lip) to moving (lower lip).
  float stomion = mouth_y;
  for (std::size_t i = 0; i + 1 < mid.size(); ++i) {
    const std::uint32_t u = mid[i], d = mid[i + 1];
    if (P[u].y < mouth_y + 0.5f * W && P[u].y > mouth_y - 0.5f * W && jaw.magnitude[u] < 0.5f * jaw.max &&
        jaw.magnitude[d] >= 0.5f * jaw.max) {
      stomion = 0.5f * (P[u].y + P[d].y);
      break;
    }
  }
  a.stomion_y = stomion;
  // Subnasale: below the tip the midline first faces down (the columella), then forward again at
  // the top of the upper lip; only the outermost surface counts (not the nostrils behind it).
  std::uint32_t sub = tip;
  bool under = false;
  for (std::uint32_t v : mid) {
    if (P[v].y >= a.tip.y || P[v].y <= stomion || P[v].z < a.tip.z - 0.7f * W) continue;
    if (N[v].y < -0.5f)
      under = true;
    else if (under && N[v].y > -0.25f) {
      sub = v;
      break;
    }
  }
  a.subnasale = P[sub];
  a.bridge = glm::vec3(a.mid_x, 0.5f * (a.eye[0].upper[1].y + a.eye[1].upper[1].y) - 0.1f * W, a.tip.z);
  a.nostril_half_width = 0.48f * W;
  // Lower lip: its underside is the first midline surface below the stomion that faces down.
  a.lower_lip_y = stomion - 0.3f * W;
  for (std::uint32_t v : mid)
    if (P[v].y < stomion && N[v].y < -0.5f) {
      a.lower_lip_y = P[v].y;
      break;
    }
  // Chin: the lowest midline point still facing forward (below it the skin turns under the jaw,
  // where drops fall off).
  std::uint32_t chin = mid.back();
  for (auto it = mid.rbegin(); it != mid.rend(); ++it)
    if (N[*it].z >= 0.55f && P[*it].y < a.lower_lip_y) {
      chin = *it;
      break;
    }
  a.chin = P[chin];
  // Jaw line: in columns from right to left, the lowest jawOpen-moved skin that still faces partly
  // forward while turning down: the edge of the jaw seen from ahead, where drops fall off.
  const float mouth_hw = 0.5f * (lateral(a, a.mouth_corner[0]) + lateral(a, a.mouth_corner[1]));
  constexpr std::size_t columns = 11;
  std::array<std::optional<std::uint32_t>, columns> best{};
  std::array<float, columns> front{};
  front.fill(-std::numeric_limits<float>::max());
  const float span = std::max(lateral(a, a.eye[0].outer), lateral(a, a.eye[1].outer)) + 0.8f * W;
  std::vector<std::pair<std::size_t, std::uint32_t>> candidates;
  for (std::uint32_t v : s.verts) {
    if (jaw.magnitude[v] < 0.04f * jaw.max || P[v].y > mouth_y ||
        (lateral(a, P[v]) < 1.5f * mouth_hw && P[v].y > a.lower_lip_y - 0.5f * W) || N[v].y > -0.15f || N[v].z < 0.2f ||
        N[v].z > 0.7f)
      continue;
    const float u = (P[v].x - a.mid_x) / span;
    if (std::abs(u) > 1.0f) continue;
    const auto bin = static_cast<std::size_t>(
        std::clamp((u + 1.0f) * 0.5f * static_cast<float>(columns), 0.0f, static_cast<float>(columns - 1)));
    candidates.emplace_back(bin, v);
    front[bin] = std::max(front[bin], P[v].z);
  }
  // The lowest of those near the front of each column (further back is the neck).
  for (auto [bin, v] : candidates)
    if (P[v].z >= front[bin] - 0.6f * W && (!best[bin] || P[v].y < P[*best[bin]].y)) best[bin] = v;
  for (const auto& b : best)
    if (b) a.jaw.push_back(P[*b]);
  if (a.jaw.empty()) a.jaw.push_back(a.chin);
  return a;
}

// The automatic route's own lids, brows, cheeks and jaw line: what the targets move.
void moved_regions(const FaceMesh& mesh, const Surface& s, const std::vector<std::string>& names, const Anchors& a,
                   std::vector<FaceRegion>& out) {
  const auto& P = mesh.rest_positions;
  const auto& N = mesh.rest_normals;
  const float W = a.scale;
  for (int sd : {L, R}) {
    const Side side = sd == L ? Side::left : Side::right;
    const Eye& e = a.eye[static_cast<std::size_t>(sd)];
    const Moved blink = moved_by(mesh, s, names, {{"eyeBlink", side}});
    const Moved squint = moved_by(mesh, s, names, {{"eyeSquint", side}});
    const Moved brow = moved_by(mesh, s, names, {{"browInnerUp", side}, {"browOuterUp", side}});
    const Moved cheek = moved_by(mesh, s, names, {{"cheekSquint", side}});
    auto rel = [](const Moved& m, std::uint32_t v, float lo, float hi) {
      return m.max > 0.0f ? smoothstep(lo, hi, m.magnitude[v] / m.max) : 0.0f;
    };
    const float brow_band = 0.55f;
    out.push_back(make_region(
        sd == L ? region_names::brow_left : region_names::brow_right, RegionSource::automatic, s, [&](std::uint32_t v) {
          return side_of(a, P[v]) == sd ? rel(brow, v, brow_band - 0.15f, brow_band + 0.1f) : 0.0f;
        }));
    out.push_back(make_region(sd == L ? region_names::upper_lid_left : region_names::upper_lid_right,
                              RegionSource::automatic, s, [&](std::uint32_t v) {
                                if (side_of(a, P[v]) != sd || P[v].y < e.inner.y) return 0.0f;
                                return rel(blink, v, 0.03f, 0.12f) *
                                       (1.0f - rel(brow, v, brow_band - 0.15f, brow_band + 0.1f));
                              }));
    out.push_back(make_region(sd == L ? region_names::lower_lid_left : region_names::lower_lid_right,
                              RegionSource::automatic, s, [&](std::uint32_t v) {
                                if (side_of(a, P[v]) != sd || glm::length(P[v] - e.centre) > 1.1f * W) return 0.0f;
                                const float y0 = polyline_y_at(e.lower, P[v].x);
                                return std::max(rel(squint, v, 0.05f, 0.2f), rel(blink, v, 0.05f, 0.15f)) *
                                       inside(P[v].y, y0 - 0.45f * W, y0, 0.05f * W);
                              }));
    if (cheek.max > 0.0f)
      out.push_back(make_region(
          sd == L ? region_names::cheek_left : region_names::cheek_right, RegionSource::automatic, s,
          [&](std::uint32_t v) {
            if (side_of(a, P[v]) != sd || N[v].z < 0.2f) return 0.0f;
            const float ytop = polyline_y_at(e.lower, P[v].x) - 0.35f * W;
            return rel(cheek, v, 0.15f, 0.3f) * (1.0f - smoothstep(ytop - 0.1f * W, ytop + 0.1f * W, P[v].y)) *
                   smoothstep(a.nostril_half_width + 0.1f * W, a.nostril_half_width + 0.3f * W, lateral(a, P[v]));
          }));
  }
  const Moved jaw = moved_by(mesh, s, names, {{"jawOpen", Side::none}});
  const float mouth_y = 0.5f * (a.mouth_corner[0].y + a.mouth_corner[1].y);
  out.push_back(make_region(region_names::jaw_line, RegionSource::automatic, s, [&](std::uint32_t v) {
    if (P[v].y > mouth_y) return 0.0f;
    return smoothstep(0.02f, 0.06f, jaw.magnitude[v] / jaw.max) * near(polyline_distance(P[v], a.jaw), 0.4f * W);
  }));
}

void finish(const FaceMesh& mesh, FaceRegion& r) {
  // Triangles wholly inside; vertices ascending already (Surface is sorted).
  std::vector<char> in(mesh.rest_positions.size(), 0);
  for (std::uint32_t v : r.vertices) in[v] = 1;
  r.triangles.clear();
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (in[tri[0]] && in[tri[1]] && in[tri[2]]) r.triangles.push_back(t);
  }
}

std::vector<std::string> target_names(const FaceMesh& mesh) {
  std::vector<std::string> names;
  for (const MorphTarget& t : mesh.morph_targets) names.push_back(t.name);
  return names;
}

// ---- sidecar ---------------------------------------------------------------------------------
// <asset>.regions.json:
//   {"regions": {"brow_left": {"vertices": [..], "weights": [..]}, "nose": [..], ...},
//    "landmarks": [68 vertex indices]}
// Indices are FaceMesh vertex indices, or with "index_space": "original" the exporter's original
// vertex ids (_ICT_VERTEX_INDEX).
std::vector<FaceRegion> read_sidecar(const FaceMesh& mesh, const std::filesystem::path& file, const RegionInputs& in,
                                     std::vector<std::uint32_t>& landmarks) {
  std::vector<FaceRegion> out;
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec || size > limits::max_json_bytes) fail(error_codes::bad_sidecar, "cannot read or too large", file.string());
  std::ifstream f(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    fail(error_codes::bad_sidecar, file.filename().string() + " is not a JSON object", "");
  const bool original = j.contains("index_space") && j["index_space"] == "original";
  std::vector<std::int64_t> first_of;
  if (original) {
    std::int64_t maxi = -1;
    for (auto o : in.original_index) maxi = std::max(maxi, o);
    if (maxi < 0 || maxi > static_cast<std::int64_t>(limits::max_face_vertices) * 4)
      fail(error_codes::bad_sidecar, "index_space original, but the mesh has no original vertex ids", "/index_space");
    first_of.assign(static_cast<std::size_t>(maxi + 1), -1);
    for (std::size_t v = in.original_index.size(); v-- > 0;)
      if (in.original_index[v] >= 0)
        first_of[static_cast<std::size_t>(in.original_index[v])] = static_cast<std::int64_t>(v);
  }
  auto vertex = [&](const json& x, const std::string& ptr) -> std::uint32_t {
    if (!x.is_number_unsigned() && !(x.is_number_integer() && x.get<std::int64_t>() >= 0))
      fail(error_codes::bad_sidecar, "vertex indices are non-negative integers", ptr);
    const auto i = x.get<std::uint64_t>();
    if (original) {
      if (i >= first_of.size() || first_of[i] < 0)
        fail(error_codes::bad_sidecar, "no vertex has original id " + std::to_string(i), ptr);
      return static_cast<std::uint32_t>(first_of[i]);
    }
    if (i >= mesh.rest_positions.size())
      fail(error_codes::bad_sidecar, "vertex " + std::to_string(i) + " past the vertex count", ptr);
    return static_cast<std::uint32_t>(i);
  };
  if (j.contains("landmarks")) {
    if (!j["landmarks"].is_array()) fail(error_codes::bad_sidecar, "landmarks must be an array", "/landmarks");
    for (std::size_t i = 0; i < j["landmarks"].size(); ++i)
      landmarks.push_back(vertex(j["landmarks"][i], pointer_join("/landmarks", i)));
  }
  if (!j.contains("regions")) return out;
  if (!j["regions"].is_object()) fail(error_codes::bad_sidecar, "regions must be an object", "/regions");
  for (auto it = j["regions"].begin(); it != j["regions"].end(); ++it) {
    const std::string ptr = pointer_join("/regions", it.key());
    const json& r = it.value();
    const json* verts = r.is_array() ? &r : (r.is_object() && r.contains("vertices") ? &r["vertices"] : nullptr);
    if (!verts || !verts->is_array())
      fail(error_codes::bad_sidecar, "a region is an array of vertices or {vertices, weights}", ptr);
    const json* weights = r.is_object() && r.contains("weights") ? &r["weights"] : nullptr;
    if (weights && (!weights->is_array() || weights->size() != verts->size()))
      fail(error_codes::bad_sidecar, "weights must match vertices one to one", pointer_join(ptr, "weights"));
    std::vector<std::pair<std::uint32_t, float>> vw;
    for (std::size_t k = 0; k < verts->size(); ++k) {
      float w = 1.0f;
      if (weights) {
        const json& x = (*weights)[k];
        if (!x.is_number() || !std::isfinite(x.get<double>()) || x.get<double>() <= 0.0 || x.get<double>() > 1.0)
          fail(error_codes::bad_sidecar, "weights are numbers in (0, 1]",
               pointer_join(pointer_join(ptr, "weights"), k));
        w = x.get<float>();
      }
      vw.emplace_back(vertex((*verts)[k], pointer_join(pointer_join(ptr, r.is_array() ? "" : "vertices"), k)), w);
    }
    std::sort(vw.begin(), vw.end());
    vw.erase(std::unique(vw.begin(), vw.end(), [](auto& x, auto& y) { return x.first == y.first; }), vw.end());
    FaceRegion fr;
    fr.name = it.key();
    fr.source = RegionSource::sidecar;
    for (auto [v, w] : vw) {
      fr.vertices.push_back(v);
      fr.weights.push_back(w);
    }
    out.push_back(std::move(fr));
  }
  return out;
}

std::vector<std::uint32_t> landmarks_from_extras(const json* extras, const std::vector<std::int64_t>& original_index,
                                                 std::size_t nv) {
  std::vector<std::uint32_t> out;
  if (!extras || !extras->is_object()) return out;
  // ICT stores landmark indices into its original vertex ids; other assets into our vertices.
  for (const char* key : {"landmarks_multiPIE68_ictVertexIndices", "landmarks68", "landmarks"}) {
    if (!extras->contains(key) || !(*extras)[key].is_array()) continue;
    const json& arr = (*extras)[key];
    const bool ict = std::string(key).find("ict") != std::string::npos && !original_index.empty();
    std::vector<std::int64_t> first;
    if (ict) {
      const std::int64_t maxi = *std::max_element(original_index.begin(), original_index.end());
      if (maxi < 0 || maxi > static_cast<std::int64_t>(nv) * 4) return {};
      first.assign(static_cast<std::size_t>(maxi + 1), -1);
      for (std::size_t v = original_index.size(); v-- > 0;)
        if (original_index[v] >= 0) first[static_cast<std::size_t>(original_index[v])] = static_cast<std::int64_t>(v);
    }
    for (const json& x : arr) {
      if (!x.is_number_integer() || x.get<std::int64_t>() < 0) return {};
      const auto i = x.get<std::uint64_t>();
      if (ict) {
        if (i >= first.size() || first[i] < 0) return {};
        out.push_back(static_cast<std::uint32_t>(first[i]));
      } else {
        if (i >= nv) return {};
        out.push_back(static_cast<std::uint32_t>(i));
      }
    }
    return out;
  }
  return out;
}

}  // namespace

std::vector<FaceRegion> regions_from_landmarks(const FaceMesh& mesh) {
  std::vector<FaceRegion> out;
  const std::optional<Anchors> a = anchors_from_landmarks(mesh);
  if (!a) return out;
  const Surface s = outward_skin(mesh);
  anchor_regions(*a, s, RegionSource::landmarks, out, true);
  for (FaceRegion& r : out) finish(mesh, r);
  return out;
}

std::vector<FaceRegion> regions_automatic(const FaceMesh& mesh, std::vector<std::string>& warnings) {
  std::vector<FaceRegion> out;
  const Surface s = outward_skin(mesh);
  if (s.verts.empty()) return out;
  const std::vector<std::string> names = target_names(mesh);
  const std::optional<Anchors> a = anchors_automatic(mesh, s, names, warnings);
  if (!a) return out;
  moved_regions(mesh, s, names, *a, out);
  anchor_regions(*a, s, RegionSource::automatic, out, false);
  if (std::none_of(out.begin(), out.end(), [](const FaceRegion& r) { return r.name == region_names::cheek_left; })) {
    // No cheekSquint in this rig: draw the cheeks from the anchors instead.
    std::vector<FaceRegion> drawn;
    anchor_regions(*a, s, RegionSource::automatic, drawn, true);
    for (FaceRegion& r : drawn)
      if (r.name == region_names::cheek_left || r.name == region_names::cheek_right) out.push_back(std::move(r));
  }
  for (FaceRegion& r : out) finish(mesh, r);
  return out;
}

void build_regions(FaceMesh& mesh, const RegionInputs& in, std::vector<std::string>& warnings) {
  std::vector<FaceRegion> result;
  std::vector<std::uint32_t> sidecar_landmarks;
  if (in.use_sidecar) {
    std::filesystem::path side = in.asset_path;
    side.replace_extension(".regions.json");
    std::error_code ec;
    if (std::filesystem::exists(side, ec)) {
      result = read_sidecar(mesh, side, in, sidecar_landmarks);
      for (FaceRegion& r : result) finish(mesh, r);
    }
  }
  if (!sidecar_landmarks.empty())
    mesh.landmarks = sidecar_landmarks;
  else
    mesh.landmarks = landmarks_from_extras(in.mesh_extras, in.original_index, mesh.rest_positions.size());
  auto add_missing = [&](std::vector<FaceRegion> more) {
    for (FaceRegion& r : more)
      if (std::none_of(result.begin(), result.end(), [&](const FaceRegion& x) { return x.name == r.name; }) &&
          !r.vertices.empty())
        result.push_back(std::move(r));
  };
  if (in.use_landmarks && mesh.landmarks.size() == 68) add_missing(regions_from_landmarks(mesh));
  // Every region name, in region_names order.
  static const std::array<std::string_view, 19> all{region_names::forehead_left,
                                                    region_names::forehead_middle,
                                                    region_names::forehead_right,
                                                    region_names::brow_left,
                                                    region_names::brow_right,
                                                    region_names::upper_lid_left,
                                                    region_names::upper_lid_right,
                                                    region_names::lower_lid_left,
                                                    region_names::lower_lid_right,
                                                    region_names::inner_eye_corner_left,
                                                    region_names::inner_eye_corner_right,
                                                    region_names::lower_lid_margin_left,
                                                    region_names::lower_lid_margin_right,
                                                    region_names::cheek_left,
                                                    region_names::cheek_right,
                                                    region_names::nose,
                                                    region_names::upper_lip,
                                                    region_names::chin,
                                                    region_names::jaw_line};
  const bool complete = std::all_of(all.begin(), all.end(), [&](std::string_view n) {
    return std::any_of(result.begin(), result.end(), [&](const FaceRegion& r) { return r.name == n; });
  });
  if (!complete) add_missing(regions_automatic(mesh, warnings));
  // Stable order: the order of region_names.
  const auto& order = all;
  auto rank = [&](const FaceRegion& r) {
    auto it = std::find(order.begin(), order.end(), r.name);
    return static_cast<std::size_t>(it - order.begin());
  };
  std::stable_sort(result.begin(), result.end(),
                   [&](const FaceRegion& x, const FaceRegion& y) { return rank(x) < rank(y); });
  for (std::string_view n : order)
    if (std::none_of(result.begin(), result.end(), [&](const FaceRegion& r) { return r.name == n; }))
      warnings.push_back("region " + std::string(n) + " not found");
  mesh.regions = std::move(result);
}

}  // namespace xf::detail

namespace xf {

std::vector<FaceRegion> derive_regions(const FaceMesh& mesh, RegionSource source, std::vector<std::string>* warnings) {
  std::vector<std::string> scratch;
  std::vector<std::string>& w = warnings ? *warnings : scratch;
  if (source == RegionSource::landmarks) {
    if (mesh.landmarks.size() != 68) w.push_back("the mesh has no 68 landmarks");
    return detail::regions_from_landmarks(mesh);
  }
  if (source == RegionSource::automatic) return detail::regions_automatic(mesh, w);
  w.push_back("sidecar regions come from a file: use load_face");
  return {};
}

RegionAgreement region_agreement(const FaceRegion& a, const FaceRegion& b) {
  auto core_in = [](const FaceRegion& x, const FaceRegion& y) {
    std::size_t core = 0, hit = 0;
    for (std::size_t i = 0; i < x.vertices.size(); ++i) {
      if (x.weights[i] < 0.5f) continue;
      ++core;
      if (std::binary_search(y.vertices.begin(), y.vertices.end(), x.vertices[i])) ++hit;
    }
    return core ? static_cast<double>(hit) / static_cast<double>(core) : 0.0;
  };
  return RegionAgreement{core_in(a, b), core_in(b, a)};
}

}  // namespace xf
