#include "xf/emission/emitter.hpp"

#include <algorithm>
#include <cmath>

#include <components/sanitize.hpp>
#include <xf/beads/bead_field.hpp>
#include <xf/surface/geometry.hpp>
#include <xf/surface/sampling.hpp>

namespace xf::emission {

namespace {

// The regions an emitter draws from, with a weight each.
std::vector<surface::WeightedRegion> source_regions(const FluidEmitter& em) {
  if (!em.region.empty()) return {{em.region, 1.0f}};
  if (em.kind == FluidKind::tears) {
    if (em.side == FaceSide::left)
      return {{region_names::lower_lid_margin_left, 1.0f}, {region_names::inner_eye_corner_left, 1.0f}};
    return {{region_names::lower_lid_margin_right, 1.0f}, {region_names::inner_eye_corner_right, 1.0f}};
  }
  std::vector<surface::WeightedRegion> out;
  for (const PatternRegion& r : sweat_pattern_regions(em.pattern)) out.push_back({r.name, r.weight});
  return out;
}

// Where each pore of the emitter sits on `positions` (the rest pose or the current one), into `out`.
void pore_positions(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, const FluidEmitter& em,
                    std::vector<glm::vec3>& out) {
  out.resize(em.pore_triangles.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = surface::point_on(mesh, positions, em.pore_triangles[i], em.pore_barycentrics[i]);
}

float target_drive(const FluidEmitter& em, const Emotion* emotion) {
  if (em.manual_drive >= 0.0f) return std::min(em.manual_drive, 1.0f);
  if (emotion == nullptr) return 0.0f;
  return emotion_drive(em.threshold, *emotion);
}

}  // namespace

bool bead_mode(const FluidEmitter& em) { return em.kind == FluidKind::sweat && em.mode == EmitMode::beads; }

bool sample_sources(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, FluidEmitter& em, Pcg32& rng) {
  const std::uint32_t count = em.kind == FluidKind::tears ? std::max(em.pore_count, 16u)
                              : bead_mode(em)             ? std::clamp(em.bead_pores, 1u, max_emitter_pores)
                                                          : std::max(em.pore_count, 1u);
  const std::vector<surface::WeightedRegion> regions = source_regions(em);
  if (!surface::sample_skin(mesh, positions, regions, count, rng, em.pore_triangles, em.pore_barycentrics))
    return false;
  em.bead_volumes.clear();
  em.bead_pairs.clear();
  em.bead_pair_distances.clear();
  if (bead_mode(em)) {
    std::vector<glm::vec3> rest;
    pore_positions(mesh, mesh.rest_positions, em, rest);
    em.bead_volumes.assign(em.pore_triangles.size(), 0.0f);
    em.bead_pairs = beads::neighbour_pairs(rest, bead_reach);
    em.bead_pair_distances = beads::pair_distances(rest, em.bead_pairs);
  }
  return true;
}

double step_drive(FluidEmitter& em, const Emotion* emotion, float dt) {
  const float target = target_drive(em, emotion);
  const float tau = target > em.drive ? em.rise_time : em.fall_time;
  em.drive += (target - em.drive) * (tau > 0.0f ? 1.0f - std::exp(-dt / tau) : 1.0f);
  em.drive = std::clamp(em.drive, 0.0f, 1.0f);
  if (!std::isfinite(em.drive)) em.drive = 0.0f;
  return std::max(0.0, double(em.rate)) * std::pow(double(em.drive), double(std::max(em.rate_exponent, 0.1f)));
}

bool step_bead_field(FluidEmitter& em, double rate_ul, float dt, float particle_volume, bool far, bool due,
                     std::vector<beads::Handover>& out) {
  out.clear();
  if (!(rate_ul > 0.0) && em.bead_volumes.empty()) return false;
  const float handover = far ? 0.0f : bead_run_particles * particle_volume;  // 0: none handed over
  const double owed_ul = em.owed;
  float elapsed = dt;
  em.owed = 0.0f;
  if (far) {
    if (!due) {
      em.owed = static_cast<float>(rate_ul * dt + owed_ul);
      return true;
    }
    elapsed = dt * static_cast<float>(far_update_stride);
  }
  const double secreted_m3 = owed_ul > 0.0 ? (rate_ul * dt + owed_ul) * 1e-9 : rate_ul * 1e-9 * dt;
  beads::step(em.bead_volumes, em.bead_pairs, em.bead_pair_distances, secreted_m3, handover,
              std::exp(-elapsed / bead_evaporation_s), out);
  return true;
}

void sweep_beads(FluidEmitter& em, const FaceMesh& mesh, std::span<const SkinDrop> drops, float particle_volume,
                 std::vector<std::uint32_t>& joins) {
  joins.clear();
  if (!bead_mode(em) || drops.empty() || em.bead_volumes.size() != em.pore_triangles.size()) return;
  thread_local std::vector<beads::Drop> at_rest;
  thread_local std::vector<float> taken;
  at_rest.resize(drops.size());
  taken.resize(drops.size());
  for (std::size_t k = 0; k < drops.size(); ++k) {
    const bool on_mesh = drops[k].triangle < mesh.triangles.size();
    at_rest[k].rest_position =
        on_mesh ? surface::point_on(mesh, mesh.rest_positions, drops[k].triangle, drops[k].barycentric)
                : glm::vec3(0.0f);
    at_rest[k].radius = on_mesh ? drops[k].radius : 0.0f;
  }
  thread_local std::vector<glm::vec3> pores;  // every tick with drops: kept, not reallocated
  pore_positions(mesh, mesh.rest_positions, em, pores);
  if (beads::sweep(em.bead_volumes, pores, at_rest, taken) == 0) return;
  // At most max_joins_per_tick particles join a tick: a flood (a game's absurd volumes) joins over
  // the following ticks instead of allocating without bound.
  constexpr std::size_t max_joins_per_tick = 64;
  const double particle_ul = double(particle_volume) * 1e9;
  if (!(particle_ul > 0.0)) return;
  double swept = em.swept;
  for (std::size_t k = 0; k < drops.size(); ++k) {
    swept += double(taken[k]) * 1e9;
    for (; swept >= particle_ul && joins.size() < max_joins_per_tick; swept -= particle_ul)
      joins.push_back(static_cast<std::uint32_t>(k));
  }
  em.swept = std::isfinite(swept) ? static_cast<float>(std::min(swept, 1e30)) : 0.0f;
}

bool needs_sources(const FluidEmitter& em) {
  return em.pore_triangles.empty() || (bead_mode(em) && (em.bead_volumes.size() != em.pore_triangles.size() ||
                                                         em.bead_pair_distances.size() != em.bead_pairs.size()));
}

}  // namespace xf::emission
