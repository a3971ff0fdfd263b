// Blush dynamics (time constants, pallor, tick independence, bad input), the smooth blend across
// region borders, and the blush system in a world — on a synthetic face patch and, when the asset
// loader is built, on the real ICT head.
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
#ifdef XF_HAVE_ASSET_LOADER
#include <xf/assets/loader.hpp>
#endif

namespace {

using namespace xf;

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

// A flat 0.2 m × 0.2 m patch of skin, 81 × 81 vertices, facing +Z, with rectangular regions.
std::shared_ptr<FaceMesh> face_patch() {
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

struct Scene {
  World world;
  Schedule schedule;
  Entity npc{};
  explicit Scene(std::shared_ptr<const FaceMesh> mesh, SkinTone tone = skin_tone_preset(Fitzpatrick::III)) {
    install_core(world, 7);
    world.register_component<Emotion>("Emotion");
    world.register_component<Face>("Face");
    world.set_resource<FaceLibrary>("face_library", {}, Persistence::transient);
    install_blush(world, schedule);
    const FaceMeshId id = world.resource<FaceLibrary>().add(std::move(mesh));
    npc = world.create();
    Face face;
    face.mesh = id;
    world.add<Face>(npc, face);
    world.add<Emotion>(npc);
    world.add<SkinTone>(npc, tone);
  }
  void feel(EmotionKind k, float i) { world.get<Emotion>(npc)[k] = i; }
  void run_seconds(double s) {
    const auto ticks = static_cast<int>(std::lround(s / clock(world).dt()));
    for (int i = 0; i < ticks; ++i) run_fixed_tick(world, schedule);
  }
  const SkinColor& color() { return world.get<SkinColor>(npc); }
};

double redness(glm::vec3 rgb) { return static_cast<double>(rgb.x) / static_cast<double>(rgb.y); }

// Vertices whose colour moved noticeably (red/green ratio up by 2%) from the rest colour.
std::size_t reddened(const SkinColor& now, const SkinColor& rest) {
  std::size_t count = 0;
  for (std::size_t v = 0; v < now.linear_rgb.size(); ++v)
    if (redness(now.linear_rgb[v]) > 1.02 * redness(rest.linear_rgb[v])) ++count;
  return count;
}

TEST(BlushSystem, ColoursEveryVertexAndFollowsEmotion) {
  const auto mesh = face_patch();
  Scene scene(mesh);
  EXPECT_EQ(scene.schedule.system_names(stage::blush), std::vector<std::string>{"blush"});
  scene.run_seconds(0.1);
  const SkinColor rest = scene.color();
  ASSERT_EQ(rest.linear_rgb.size(), mesh->rest_positions.size());
  ASSERT_EQ(rest.blood.size(), mesh->rest_positions.size());
  ASSERT_EQ(scene.world.get<SkinTone>(scene.npc).regions.size(), mesh->regions.size() + 1);  // + the surround
  scene.feel(EmotionKind::happiness, 1.0f);
  scene.run_seconds(15.0);
  const SkinColor& happy = scene.color();
  const std::uint32_t cheek = mesh->regions[1].vertices[mesh->regions[1].vertices.size() / 2];
  const std::uint32_t forehead = mesh->regions[0].vertices[mesh->regions[0].vertices.size() / 2];
  EXPECT_GT(redness(happy.linear_rgb[cheek]), 1.05 * redness(rest.linear_rgb[cheek]));
  EXPECT_DOUBLE_EQ(redness(happy.linear_rgb[forehead]), redness(rest.linear_rgb[forehead]));
  EXPECT_GT(happy.blood[cheek].x, rest.blood[cheek].x);
  for (const glm::vec3& c : happy.linear_rgb) ASSERT_TRUE(std::isfinite(c.x) && c.x > 0.0f && c.x < 1.0f);
  EXPECT_GT(happy.revision, rest.revision);
}

// The rest colour, then the colour after feeling `k` fully for 20 s (well past the onset constants).
std::pair<SkinColor, SkinColor> colour_before_after(std::shared_ptr<const FaceMesh> mesh, EmotionKind k) {
  Scene s(std::move(mesh));
  s.run_seconds(0.05);
  const SkinColor rest = s.color();
  s.feel(k, 1.0f);
  s.run_seconds(20.0);
  return {rest, s.color()};
}

TEST(BlushSystem, AngerReddensMoreAreaThanHappinessAndFearPales) {
  const auto mesh = face_patch();
  const auto colour_after = [&](EmotionKind k) { return colour_before_after(mesh, k); };
  const auto [rest_a, anger] = colour_after(EmotionKind::anger);
  const auto [rest_h, happy] = colour_after(EmotionKind::happiness);
  const auto [rest_f, fear] = colour_after(EmotionKind::fear);
  const std::size_t anger_area = reddened(anger, rest_a), happy_area = reddened(happy, rest_h);
  EXPECT_GT(happy_area, 0u);
  EXPECT_GT(anger_area, 2 * happy_area);
  EXPECT_EQ(reddened(fear, rest_f), 0u);
  const std::uint32_t nose = mesh->regions[3].vertices[mesh->regions[3].vertices.size() / 2];
  EXPECT_LT(redness(fear.linear_rgb[nose]), redness(rest_f.linear_rgb[nose]));
  EXPECT_GT(fear.linear_rgb[nose].y, rest_f.linear_rgb[nose].y);  // pallor: lighter
}

TEST(BlushSystem, DeterministicAndNaNProof) {
  const auto mesh = face_patch();
  Scene a(mesh), b(mesh);
  for (Scene* s : {&a, &b}) {
    s->feel(EmotionKind::anger, 0.6f);
    s->feel(EmotionKind::fear, 0.3f);
    s->run_seconds(2.0);
  }
  EXPECT_EQ(a.world.hash_state(), b.world.hash_state());
  // Garbage written by gameplay is repaired, never propagated.
  SkinTone& tone = a.world.get<SkinTone>(a.npc);
  tone.melanin = std::nanf("");
  tone.rest.hemoglobin = std::numeric_limits<float>::infinity();
  tone.regions[2].oxygenation = std::nanf("");
  a.feel(EmotionKind::happiness, std::nanf(""));
  a.run_seconds(0.5);
  for (const BloodState& r : a.world.get<SkinTone>(a.npc).regions)
    ASSERT_TRUE(std::isfinite(r.hemoglobin) && std::isfinite(r.oxygenation));
  for (const glm::vec3& c : a.color().linear_rgb)
    ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
}

// Every SkinTone field and every emotion a game might fill with NaN, an infinity or an out-of-range
// value: after a tick the tone, its regions, the emotion and the colour are finite and in range.
TEST(BlushSystem, HostileSkinToneAndEmotionValuesAreClampedBeforeTheyReachTheState) {
  const auto mesh = face_patch();
  const float inf = std::numeric_limits<float>::infinity();
  for (const float bad : {std::nanf(""), inf, -inf, -3.0f, 1e30f}) {
    Scene s(mesh);
    s.run_seconds(0.1);  // the regions exist
    SkinTone& tone = s.world.get<SkinTone>(s.npc);
    for (float* f :
         {&tone.melanin, &tone.eumelanin_ratio, &tone.rest.hemoglobin, &tone.rest.oxygenation, &tone.oiliness,
          &tone.blush.flush_onset_s, &tone.blush.flush_decay_s, &tone.blush.pallor_onset_s, &tone.blush.pallor_decay_s,
          &tone.blush.anger_flush, &tone.blush.happiness_flush, &tone.blush.embarrassment_flush,
          &tone.blush.sadness_flush, &tone.blush.fear_pallor, &tone.blush.flush_oxygenation,
          &tone.blush.fear_deoxygenation, &tone.blush.blend_radius_m, &tone.blush.exaggeration})
      *f = bad;
    ASSERT_FALSE(tone.regions.empty());
    for (BloodState& r : tone.regions) r = {bad, bad};
    for (float& e : s.world.get<Emotion>(s.npc).intensity) e = bad;
    s.run_seconds(0.5);
    const SkinTone& t = s.world.get<SkinTone>(s.npc);
    for (float f :
         {t.melanin, t.eumelanin_ratio, t.rest.oxygenation, t.oiliness, t.blush.fear_pallor, t.blush.flush_oxygenation})
      EXPECT_TRUE(f >= 0.0f && f <= 1.0f) << bad << ": " << f;
    EXPECT_TRUE(t.rest.hemoglobin >= 0.0f && t.rest.hemoglobin <= max_hemoglobin) << bad;
    for (float f : {t.blush.flush_onset_s, t.blush.flush_decay_s, t.blush.pallor_onset_s, t.blush.pallor_decay_s,
                    t.blush.anger_flush, t.blush.happiness_flush, t.blush.embarrassment_flush, t.blush.sadness_flush,
                    t.blush.fear_deoxygenation})
      EXPECT_TRUE(std::isfinite(f) && f >= 0.0f) << bad << ": " << f;
    EXPECT_TRUE(std::isfinite(t.blush.blend_radius_m) && t.blush.blend_radius_m > 0.0f) << bad;
    EXPECT_TRUE(std::isfinite(t.blush.exaggeration)) << bad;
    for (const BloodState& r : t.regions) {
      EXPECT_TRUE(r.hemoglobin >= 0.0f && r.hemoglobin <= max_hemoglobin) << bad << ": " << r.hemoglobin;
      EXPECT_TRUE(r.oxygenation >= 0.0f && r.oxygenation <= 1.0f) << bad << ": " << r.oxygenation;
    }
    for (float e : s.world.get<Emotion>(s.npc).intensity) EXPECT_TRUE(e >= 0.0f && e <= 1.0f) << bad << ": " << e;
    for (const glm::vec3& c : s.color().linear_rgb)
      ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)) << bad;
  }
}

TEST(BlushSystem, SnapshotRestoreReplaysTheSameBlush) {
  const auto mesh = face_patch();
  Scene s(mesh);
  s.feel(EmotionKind::embarrassment, 0.9f);
  s.run_seconds(1.0);
  const std::vector<std::byte> snap = s.world.snapshot();
  s.run_seconds(2.0);
  const std::uint64_t first = s.world.hash_state();
  const std::vector<glm::vec3> first_colour = s.color().linear_rgb;
  s.world.restore(snap);
  s.run_seconds(2.0);
  EXPECT_EQ(s.world.hash_state(), first);
  EXPECT_EQ(s.color().linear_rgb, first_colour);  // the transient colour is rebuilt from the restored state
}

TEST(BlushSystem, WithoutFaceLibraryOrEmotionItStillRuns) {
  World world;
  Schedule schedule;
  install_core(world, 1);
  world.register_component<Face>("Face");
  install_blush(world, schedule);
  const Entity e = world.create();
  world.add<Face>(e, Face{});
  world.add<SkinTone>(e, SkinTone{});
  EXPECT_NO_THROW(run_fixed_tick(world, schedule));
  EXPECT_FALSE(world.has<SkinColor>(e));
}

#ifdef XF_HAVE_ASSET_LOADER
TEST(BlushSystem, IctHeadAngerFloodsMoreThanHappiness) {
  const LoadResult loaded =
      load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
  ASSERT_TRUE(loaded.face) << (loaded.error ? loaded.error->message : "");
  ASSERT_FALSE(loaded.face->regions.empty());
  const auto colour_after = [&](EmotionKind k) { return colour_before_after(loaded.face, k); };
  const auto [rest_a, anger] = colour_after(EmotionKind::anger);
  const auto [rest_h, happy] = colour_after(EmotionKind::happiness);
  ASSERT_EQ(anger.linear_rgb.size(), loaded.face->rest_positions.size());
  const std::size_t anger_area = reddened(anger, rest_a), happy_area = reddened(happy, rest_h);
  std::printf("ICT head: %zu of %zu vertices redden in anger, %zu in happiness (%zu regions)\n", anger_area,
              anger.linear_rgb.size(), happy_area, loaded.face->regions.size());
  EXPECT_GT(happy_area, 100u);
  EXPECT_GT(anger_area, 2 * happy_area);
}
#endif

}  // namespace
