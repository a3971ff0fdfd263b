#include "xf/facs/expression.hpp"

#include <algorithm>
#include <cmath>

namespace xf::facs {

namespace {

float sanitize(float x) { return std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 0.0f; }

std::int64_t seconds_to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// Time to the next spontaneous blink: a refractory minimum plus an exponential tail, so the mean
// interval is 60 / rate seconds (blinks arrive roughly as a Poisson process past the refractory gap).
std::int64_t blink_interval_ns(const BlinkParams& p, Pcg32& rng) {
  const double mean = 60.0 / static_cast<double>(p.rate_per_min);
  const double tail = std::max(mean - static_cast<double>(p.min_interval_s), 0.0);
  const double u = static_cast<double>(rng.uniform01());  // [0, 1): 1 - u is never 0
  return seconds_to_ns(static_cast<double>(p.min_interval_s) - tail * std::log(1.0 - u));
}

bool blink_suppressed(const BlinkParams& p, const std::array<float, au_slot_count>& targets) {
  for (const auto& [au, threshold] : p.suppress_when)
    if (std::max(targets[au_slot(au, 0)], targets[au_slot(au, 1)]) > threshold) return true;
  return false;
}

const std::size_t kBlinkAu = *find_au(CodeKind::au, 45);

}  // namespace

void set_au(AuPose& pose, std::size_t au, Side side, float intensity) {
  if (au >= au_count) throw FacsError("set_au: AU index " + std::to_string(au) + " out of range");
  if (!std::isfinite(intensity) || intensity < 0.0f || intensity > 1.0f)
    throw FacsError("set_au " + au_label(au) + ": intensity must be in 0..1");
  for (std::size_t s = 0; s < 2; ++s) {
    if (side != Side::both && static_cast<std::size_t>(side) != s) continue;
    pose.manual[au_slot(au, s)] = intensity;
    pose.manual_active[au_slot(au, s)] = 1;
  }
}

void set_au(AuPose& pose, std::string_view code, float intensity) {
  const AuCode c = parse_au_code(code);
  set_au(pose, c.au, c.side, intensity);
}

void clear_au(AuPose& pose, std::size_t au, Side side) {
  if (au >= au_count) return;
  for (std::size_t s = 0; s < 2; ++s) {
    if (side != Side::both && static_cast<std::size_t>(side) != s) continue;
    pose.manual[au_slot(au, s)] = 0.0f;
    pose.manual_active[au_slot(au, s)] = 0;
  }
}

void clear_manual(AuPose& pose) {
  pose.manual.fill(0.0f);
  pose.manual_active.fill(0);
}

float au_intensity(const AuPose& pose, std::size_t au, Side side) {
  const float l = pose.intensity.at(au_slot(au, 0)), r = pose.intensity.at(au_slot(au, 1));
  return side == Side::left ? l : side == Side::right ? r : std::max(l, r);
}

void pose_targets(const FacsLibrary& lib, const AuPose& pose, const Emotion* emotion,
                  std::array<float, au_slot_count>& targets) {
  targets.fill(0.0f);
  if (pose.use_emotion && emotion) {
    const PresetFamily* family = lib.presets.find(pose.family);
    if (!family) throw FacsError("AuPose.family '" + pose.family + "' is not a loaded preset family");
    emotion_targets(*family, *emotion, pose.emotion_gain, targets);
  }
  for (std::size_t i = 0; i < au_slot_count; ++i) {
    if (!pose.manual_active[i]) continue;
    const float m = sanitize(pose.manual[i]);
    switch (pose.manual_blend) {
      case ManualBlend::add:
        targets[i] = std::min(targets[i] + m, 1.0f);
        break;
      case ManualBlend::max:
        targets[i] = std::max(targets[i], m);
        break;
      case ManualBlend::replace:
        targets[i] = m;
        break;
    }
  }
  apply_target_rules(lib.rules, targets);
}

void step_pose(const FacsLibrary& lib, AuPose& pose, const Emotion* emotion, std::int64_t t0_ns, std::int64_t t1_ns,
               Pcg32& rng) {
  std::array<float, au_slot_count> targets;
  pose_targets(lib, pose, emotion, targets);

  const auto& cat = catalogue();
  std::array<float, au_slot_count> out;
  for (std::size_t i = 0; i < au_slot_count; ++i) {
    AuChannel& c = pose.channels[i];
    const AuInfo& info = cat[i / 2];
    retarget(c, targets[i], t0_ns, info.onset_s, info.offset_s);
    c.value = evaluate(c, t1_ns);
    out[i] = c.value;
  }

  // Autonomic blinking: blink start times are drawn ahead and fall between ticks, and the lid curve
  // is evaluated from the blink's own start time, so the blink sequence and shape are the same at
  // any tick rate.
  const BlinkParams& bp = lib.rules.blink;
  if (!pose.blink_enabled || !(bp.rate_per_min > 0.0f)) {
    pose.next_blink_ns = -1;  // rescheduled from "now" when blinking resumes
  } else {
    if (pose.next_blink_ns < 0) pose.next_blink_ns = t0_ns + blink_interval_ns(bp, rng);
    const bool suppressed = blink_suppressed(bp, targets);
    while (pose.next_blink_ns <= t1_ns) {
      if (!suppressed) pose.blink_start_ns = pose.next_blink_ns;
      pose.next_blink_ns += blink_interval_ns(bp, rng);
    }
  }
  if (pose.blink_start_ns >= 0) {
    const float b = blink_value(bp.shape, static_cast<double>(t1_ns - pose.blink_start_ns) * 1e-9);
    for (std::size_t s = 0; s < 2; ++s) out[au_slot(kBlinkAu, s)] = std::max(out[au_slot(kBlinkAu, s)], b);
  }

  apply_output_rules(lib.rules, out);
  for (std::size_t i = 0; i < au_slot_count; ++i) pose.intensity[i] = sanitize(out[i]);
}

FaceRig FaceRig::build(const FaceMesh& mesh, const FacsLibrary& lib) {
  std::vector<std::string> names;
  names.reserve(mesh.morph_targets.size());
  for (const auto& t : mesh.morph_targets) names.push_back(t.name);
  const auto it = lib.rig_overrides.find(mesh.name);
  FaceRig rig;
  rig.mapping = build_rig_mapping(names, lib.rig_table, it == lib.rig_overrides.end() ? nullptr : &it->second);
  rig.deform = DeformCache::build(mesh);
  return rig;
}

bool pose_face(const FaceMesh& mesh, const FaceRig& rig, DeformState& state,
               const std::array<float, au_slot_count>& intensity, Face& face, bool full) {
  const std::size_t nv = mesh.rest_positions.size();
  const std::size_t nt = mesh.morph_targets.size();
  bool resized = false;
  if (face.morph_weights.size() != nt) {
    face.morph_weights.assign(nt, 0.0f);
    resized = true;
  }
  if (face.positions.size() != nv || face.normals.size() != nv) {
    face.positions = mesh.rest_positions;
    face.normals.assign(nv, glm::vec3(0.0f, 0.0f, 1.0f));
    resized = true;
  }
  std::vector<float> weights;
  morph_weights(rig.mapping, intensity, weights);
  std::vector<std::uint32_t> changed;
  for (std::uint32_t t = 0; t < nt; ++t)
    if (weights[t] != face.morph_weights[t]) changed.push_back(t);
  face.morph_weights = weights;
  if (full || resized || !state.valid_for(rig.deform)) {
    deform_full(mesh, rig.deform, state, face.morph_weights, face.positions, face.normals);
    return resized || !changed.empty();
  }
  deform_changed(mesh, rig.deform, state, changed, face.morph_weights, face.positions, face.normals);
  return !changed.empty();
}

}  // namespace xf::facs
