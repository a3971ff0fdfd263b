// Blush dynamics (time constants, pallor, tick independence, bad input) and the smooth blend across
// region borders, on a synthetic face patch. The blush system in a world: tests/systems/blush.
#include <gtest/gtest.h>

#include <cmath>
#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/skin_color.hpp>
#include <components/skin_tone.hpp>
#include <cstdio>
#include <limits>
#include <memory>
#include <systems/blush/blush_system.hpp>

#include <xf/blush/dynamics.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>
#include "face_patch.hpp"
#ifdef XF_HAVE_ASSET_LOADER
#include <xf/assets/loader.hpp>
#endif

namespace {

using namespace xf;
using xf::test::face_patch;

Emotion feeling(EmotionKind k, float intensity) {
  Emotion e;
  e[k] = intensity;
  return e;
}

// Runs the pure dynamics for one region for `seconds` at tick dt.
BloodState run(BloodState s, const Emotion& e, const RegionResponse& r, const SkinTone& tone, double seconds,
               float dt) {
  const auto ticks = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < ticks; ++i) s = blush_step(s, blush_target(e, r, tone), tone, dt);
  return s;
}

TEST(BlushDynamics, FlushRisesAndDecaysWithItsTimeConstants) {
  const SkinTone tone = skin_tone_preset(Fitzpatrick::III);
  const RegionResponse cheek = region_response("cheek_left");
  const Emotion anger = feeling(EmotionKind::anger, 1.0f);
  const BloodState target = blush_target(anger, cheek, tone);
  const float rise = target.hemoglobin - tone.rest.hemoglobin;
  ASSERT_NEAR(target.hemoglobin, tone.rest.hemoglobin * (1.0f + tone.blush.anger_flush), 1e-6f);
  ASSERT_GT(target.oxygenation, tone.rest.oxygenation);  // dilation brings better-oxygenated blood
  constexpr float dt = 1.0f / 60.0f;
  const float tau_on = tone.blush.flush_onset_s, tau_off = tone.blush.flush_decay_s;
  // After one onset constant: 1 − 1/e of the way; after ten: at the peak.
  const BloodState one_tau = run(tone.rest, anger, cheek, tone, tau_on, dt);
  EXPECT_NEAR((one_tau.hemoglobin - tone.rest.hemoglobin) / rise, 1.0 - std::exp(-1.0), 2e-3);
  const BloodState peak = run(tone.rest, anger, cheek, tone, 10.0 * tau_on, dt);
  EXPECT_NEAR(peak.hemoglobin, target.hemoglobin, 1e-4f * target.hemoglobin);
  EXPECT_NEAR(peak.oxygenation, target.oxygenation, 1e-4f);
  // Emotion gone: back towards rest with the (longer) decay constant.
  const BloodState decayed = run(peak, Emotion{}, cheek, tone, tau_off, dt);
  EXPECT_NEAR((decayed.hemoglobin - tone.rest.hemoglobin) / (peak.hemoglobin - tone.rest.hemoglobin), std::exp(-1.0),
              2e-3);
  EXPECT_GT(tau_off, tau_on);  // "seconds to build and longer to go"
}

TEST(BlushDynamics, FearDrainsBloodAndOxygenQuickly) {
  const SkinTone tone = skin_tone_preset(Fitzpatrick::II);
  const RegionResponse forehead = region_response("forehead_middle");
  const Emotion fear = feeling(EmotionKind::fear, 1.0f);
  const BloodState target = blush_target(fear, forehead, tone);
  EXPECT_NEAR(target.hemoglobin, tone.rest.hemoglobin * (1.0f - tone.blush.fear_pallor), 1e-6f);
  EXPECT_NEAR(target.oxygenation, tone.rest.oxygenation - tone.blush.fear_deoxygenation, 1e-6f);
  const BloodState after = run(tone.rest, fear, forehead, tone, tone.blush.pallor_onset_s, 1.0f / 60.0f);
  EXPECT_NEAR((tone.rest.hemoglobin - after.hemoglobin) / (tone.rest.hemoglobin - target.hemoglobin),
              1.0 - std::exp(-1.0), 2e-3);
  EXPECT_LT(after.oxygenation, tone.rest.oxygenation);
  // Recovery uses the pallor decay constant.
  const BloodState pale = run(tone.rest, fear, forehead, tone, 30.0, 1.0f / 60.0f);
  const BloodState back = run(pale, Emotion{}, forehead, tone, tone.blush.pallor_decay_s, 1.0f / 60.0f);
  EXPECT_NEAR((tone.rest.hemoglobin - back.hemoglobin) / (tone.rest.hemoglobin - pale.hemoglobin), std::exp(-1.0),
              2e-3);
}

TEST(BlushDynamics, IndependentOfTickLength) {
  const SkinTone tone;
  const RegionResponse nose = region_response("nose");
  const Emotion e = feeling(EmotionKind::sadness, 0.7f);
  const BloodState a = run(tone.rest, e, nose, tone, 6.0, 1.0f / 60.0f);
  const BloodState b = run(tone.rest, e, nose, tone, 6.0, 1.0f / 30.0f);
  const BloodState c = run(tone.rest, e, nose, tone, 6.0, 0.5f);
  EXPECT_NEAR(a.hemoglobin, b.hemoglobin, 1e-5f);
  EXPECT_NEAR(a.hemoglobin, c.hemoglobin, 1e-5f);
  EXPECT_GT(a.hemoglobin, tone.rest.hemoglobin);
}

TEST(BlushDynamics, RegionsFollowTheDesignTable) {
  const SkinTone tone;
  const auto raised = [&](std::string_view region, EmotionKind k) {
    return blush_target(feeling(k, 1.0f), region_response(region), tone).hemoglobin > tone.rest.hemoglobin;
  };
  for (std::string_view r : {"forehead_left", "cheek_right", "nose", "chin", "brow_left", "ear_left", "neck"})
    EXPECT_TRUE(raised(r, EmotionKind::anger)) << r;
  EXPECT_TRUE(raised("cheek_left", EmotionKind::happiness));
  EXPECT_TRUE(raised("cheek_right", EmotionKind::embarrassment));
  EXPECT_FALSE(raised("forehead_middle", EmotionKind::happiness));
  EXPECT_FALSE(raised("chin", EmotionKind::embarrassment));
  EXPECT_TRUE(raised("lower_lid_left", EmotionKind::sadness));
  EXPECT_TRUE(raised("nose", EmotionKind::sadness));
  EXPECT_FALSE(raised("cheek_left", EmotionKind::sadness));
  EXPECT_FALSE(raised("cheek_left", EmotionKind::surprise));
  // Sadness is a slight flush, anger a strong one.
  EXPECT_LT(blush_target(feeling(EmotionKind::sadness, 1.0f), region_response("nose"), tone).hemoglobin,
            blush_target(feeling(EmotionKind::anger, 1.0f), region_response("nose"), tone).hemoglobin);
  EXPECT_LT(blush_target(feeling(EmotionKind::fear, 1.0f), region_response("cheek_left"), tone).hemoglobin,
            tone.rest.hemoglobin);
}

TEST(BlushDynamics, BadInputNeverBecomesNaN) {
  SkinTone tone;
  Emotion e;
  e[EmotionKind::anger] = std::nanf("");
  e[EmotionKind::fear] = std::numeric_limits<float>::infinity();
  e[EmotionKind::happiness] = -5.0f;
  const BloodState t = blush_target(e, region_response("cheek_left"), tone);
  EXPECT_TRUE(std::isfinite(t.hemoglobin) && std::isfinite(t.oxygenation));
  EXPECT_LE(t.hemoglobin, max_hemoglobin);
  const BloodState s = blush_step(tone.rest, t, tone, std::nanf(""));
  EXPECT_EQ(s.hemoglobin, tone.rest.hemoglobin);  // no time passes
  const BloodState huge = blush_step(tone.rest, t, tone, 1e30f);
  EXPECT_NEAR(huge.hemoglobin, t.hemoglobin, 1e-7f);
  // Saturating emotions stay inside the table's range.
  tone.rest.hemoglobin = 0.09f;
  const Emotion all = [] {
    Emotion x;
    x.intensity.fill(1.0f);
    x[EmotionKind::fear] = 0.0f;
    return x;
  }();
  EXPECT_LE(blush_target(all, region_response("cheek_left"), tone).hemoglobin, max_hemoglobin);
}

float influence_of(const BlushMeshData& d, std::uint32_t v, std::uint32_t region) {
  for (std::uint32_t k = d.offsets[v]; k < d.offsets[v + 1]; ++k)
    if (d.region[k] == region) return d.influence[k];
  return 0.0f;
}

TEST(BlushFalloff, InfluencesSumToOneAndRampSmoothlyAcrossBorders) {
  const auto mesh = face_patch();
  const float radius = 0.03f;
  const BlushMeshData d = build_blush_mesh_data(*mesh, radius);
  ASSERT_EQ(d.offsets.size(), mesh->rest_positions.size() + 1);
  ASSERT_EQ(d.responses.size(), mesh->regions.size() + 1);  // the regions, then the surround
  EXPECT_EQ(d.influenced_vertices, mesh->rest_positions.size());
  for (std::uint32_t v = 0; v < mesh->rest_positions.size(); ++v) {
    float total = 0.0f;
    for (std::uint32_t k = d.offsets[v]; k < d.offsets[v + 1]; ++k) total += d.influence[k];
    ASSERT_NEAR(total, 1.0f, 1e-5f) << v;
  }
  // Walk along the row y = -0.035 from inside cheek_left (x 0.03–0.07) out to the patch's edge.
  constexpr std::uint32_t n = 81;
  const std::uint32_t row = 26;
  float last = influence_of(d, row * n + 60, 1), max_step = 0.0f;
  EXPECT_GT(last, 0.5f);
  for (std::uint32_t x = 61; x < n; ++x) {  // x = 0.05 … 0.10
    const float w = influence_of(d, row * n + x, 1);
    EXPECT_LE(w, last + 1e-6f);
    max_step = std::max(max_step, last - w);
    last = w;
  }
  const float at_border = influence_of(d, row * n + 68, 1);  // x = 0.07
  EXPECT_GT(at_border, 0.2f);
  EXPECT_LT(at_border, 0.7f);
  EXPECT_GT(influence_of(d, row * n + 72, 1), 0.0f);  // 1 cm outside: still some colour
  EXPECT_EQ(influence_of(d, row * n + 80, 1), 0.0f);  // a blend radius from every cheek vertex: none
  EXPECT_LT(max_step, 0.12f);                         // a ramp over centimetres, no jump between neighbours
  EXPECT_GT(influence_of(d, row * n + 80, static_cast<std::uint32_t>(mesh->regions.size())), 0.9f);  // surround
  EXPECT_THROW((void)build_blush_mesh_data(*mesh, 0.0f), std::invalid_argument);
  EXPECT_THROW((void)build_blush_mesh_data(*mesh, std::nanf("")), std::invalid_argument);
}

}  // namespace
