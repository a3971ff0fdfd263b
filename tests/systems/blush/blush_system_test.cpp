// The blush stage in a world (systems/blush): every vertex coloured, following emotion, anger over
// more area than happiness, fear pale, deterministic and NaN-proof, snapshots, missing resources —
// on a synthetic face patch and, when the asset loader is built, on the real ICT head.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/skin_color.hpp>
#include <components/skin_tone.hpp>
#include <systems/blush/blush_system.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>
#ifdef XF_HAVE_ASSET_LOADER
#include <xf/assets/loader.hpp>
#endif

#include "face_patch.hpp"

namespace {

using namespace xf;
using xf::test::face_patch;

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
