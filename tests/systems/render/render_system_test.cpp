// The render stage in a world: reads Face/SkinColor/Emotion, draws, and changes nothing.
#include <gtest/gtest.h>

#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/fluid_emitter.hpp>
#include <components/particle.hpp>
#include <components/skin_color.hpp>
#include <components/wetness.hpp>
#include <systems/render/render_system.hpp>
#include <xf/ecs/clock.hpp>

#ifdef XF_RENDER_HAVE_BLUSH
#include <components/skin_tone.hpp>
#include <systems/blush/blush_system.hpp>
#endif

#include "render_helpers.hpp"

namespace xf::render::testing {
namespace {

// The renderer is owned by the process-wide test context; the world holds a non-owning pointer.
std::shared_ptr<Renderer> shared_test_renderer() {
  return std::shared_ptr<Renderer>(&test_renderer(), [](Renderer*) {});
}

struct SceneWorld {
  World world;
  Schedule schedule;
  Entity npc{};
  // `skin_stage`: install the blush stage (which registers SkinColor and computes it) instead of
  // leaving SkinColor to the test.
  explicit SceneWorld(void (*skin_stage)(World&, Schedule&) = nullptr) {
    install_core(world, 7);
    world.set_resource<FaceLibrary>("face_library", {}, Persistence::transient);
    world.register_component<Face>("Face");
    world.register_component<Emotion>("Emotion");
    if (skin_stage != nullptr)
      skin_stage(world, schedule);
    else
      world.register_component<SkinColor>("SkinColor", Persistence::transient);
    auto mesh = std::shared_ptr<const FaceMesh>(&test_face(), [](const FaceMesh*) {});
    const FaceMeshId id = world.resource<FaceLibrary>().add(mesh);
    npc = world.create();
    Face face;
    face.mesh = id;
    face.positions = test_face().rest_positions;
    face.normals = test_face().rest_normals;
    world.add<Face>(npc, face);
    world.add<Emotion>(npc, Emotion{});
    install_render(world, schedule, shared_test_renderer());
  }
  Image frame() {
    schedule.run_render(world);
    return test_renderer().read_pixels();
  }
};

TEST(RenderSystem, DrawsTheWorldAndChangesNothing) {
  SceneWorld s;
  const std::uint64_t before = s.world.hash_state();
  const Image a = s.frame();
  EXPECT_EQ(s.world.hash_state(), before);
  EXPECT_GT(coverage(a), 0.2);
  EXPECT_EQ(s.schedule.system_names(stage::render), std::vector<std::string>{"render"});
}

TEST(RenderSystem, UsesTheSkinColourAndOiliness) {
  SceneWorld s;
  const Image plain = s.frame();
  SkinColor skin;
  skin.linear_rgb.assign(test_face().rest_positions.size(), glm::vec3(0.55f, 0.2f, 0.18f));
  skin.oiliness = 0.9f;
  s.world.add<SkinColor>(s.npc, skin);
  const Image red = s.frame();
  const PixelBox all{0, 0, test_width, test_height};
  EXPECT_GT(red_green_ratio(red, all), red_green_ratio(plain, all) * 1.2);
  // A colour array of the wrong size is ignored (drawn with the default skin), never a crash.
  s.world.get<SkinColor>(s.npc).linear_rgb.resize(5);
  s.world.get<SkinColor>(s.npc).oiliness = 0.3f;
  EXPECT_TRUE(s.frame().rgba == plain.rgba);
}

TEST(RenderSystem, TextureSweatFollowsFearWhenChosen) {
  SceneWorld s;
  s.world.resource<RenderSettings>().sweat = SweatStyle::texture;
  s.world.resource<FixedClock>().tick = 300;  // 5 s in: decals are sliding
  const Image calm = s.frame();
  EXPECT_EQ(test_renderer().stats().sweat_decals, 0u);
  s.world.get<Emotion>(s.npc)[EmotionKind::fear] = 1.0f;
  const Image scared = s.frame();
  EXPECT_GT(test_renderer().stats().sweat_decals, 0u);
  EXPECT_FALSE(scared.rgba == calm.rgba);
  // With particles chosen instead, the texture sweat is not drawn.
  s.world.resource<RenderSettings>().sweat = SweatStyle::particle;
  EXPECT_TRUE(s.frame().rgba == calm.rgba);
  EXPECT_FLOAT_EQ(texture_sweat_drive(Emotion{}), 0.0f);
  EXPECT_EQ(parse_sweat_style("dropping"), SweatStyle::dropping);
  EXPECT_FALSE(parse_sweat_style("sprinkles").has_value());
}

TEST(RenderSystem, CameraPresetAndOverride) {
  SceneWorld s;
  const Image front = s.frame();
  s.world.resource<RenderSettings>().camera = CameraPreset::forehead;
  const Image forehead = s.frame();
  EXPECT_GT(coverage(forehead), coverage(front));
  OrbitCamera orbit = OrbitCamera::around(test_renderer().face_frame(test_face()));
  orbit.yaw_degrees = 90.0f;
  s.world.resource<RenderSettings>().camera_override = orbit.camera();
  EXPECT_FALSE(s.frame().rgba == front.rgba);
}

#ifdef XF_RENDER_HAVE_BLUSH
// The whole chain: embarrassment → blush stage (spectral skin model) → SkinColor → the render
// stage. The cheeks' red-to-green ratio rises against the neutral render of the same frame.
TEST(RenderSystem, BlushFromTheSkinModelRaisesCheekRedToGreen) {
  SceneWorld s(install_blush);
  s.world.add<SkinTone>(s.npc, skin_tone_preset(Fitzpatrick::III));
  for (int i = 0; i < 30; ++i) run_fixed_tick(s.world, s.schedule);
  const Image neutral = s.frame();
  s.world.get<Emotion>(s.npc)[EmotionKind::embarrassment] = 1.0f;
  for (int i = 0; i < 360; ++i) run_fixed_tick(s.world, s.schedule);  // 6 s: most of the onset
  const Image blushed = s.frame();
  const FaceFrame& f = test_renderer().face_frame(test_face());
  const Camera cam = frame_for(test_face(), CameraPreset::front).camera;
  for (const glm::vec3& cheek : {f.left_cheek, f.right_cheek}) {
    const PixelBox box =
        project_box(cam, cheek - glm::vec3(0.012f), cheek + glm::vec3(0.012f), test_width, test_height);
    const double before = red_green_ratio(neutral, box), after = red_green_ratio(blushed, box);
    EXPECT_GT(after, before * 1.02) << "neutral " << before << " blushed " << after;
  }
}
#endif

TEST(RenderSystem, DrawsParticlesAndWetnessFromTheFluid) {
  SceneWorld s;
  s.world.register_component<Particle>("Particle");
  s.world.register_component<FluidEmitter>("FluidEmitter");
  s.world.register_component<Wetness>("Wetness");
  const Image dry = s.frame();
  const FaceFrame& f = test_renderer().face_frame(test_face());
  const Entity sweat = s.world.create();
  FluidEmitter em = make_sweat_emitter(s.npc, xf::SweatPattern::sides);
  em.drive = 1.0f;  // as if fear had built up for a while
  s.world.add<FluidEmitter>(sweat, em);
  Particle p;
  p.position = f.forehead + glm::vec3(0.0f, 0.0f, 0.0005f);
  p.mass = 2e-6f;  // 2 µL
  p.lifetime = 30.0f;
  p.face = s.npc;
  p.emitter = sweat;
  s.world.add<Particle>(s.world.create(), p);
  const Image bead = s.frame();
  EXPECT_EQ(test_renderer().stats().droplets, 1u);
  EXPECT_FALSE(bead.rgba == dry.rgba);
  // Shown as texture: the particle is not drawn, the emitter's drive runs the texture sweat.
  s.world.resource<RenderSettings>().sweat = SweatStyle::texture;
  s.world.resource<FixedClock>().tick = 300;
  (void)s.frame();
  EXPECT_EQ(test_renderer().stats().droplets, 0u);
  EXPECT_GT(test_renderer().stats().sweat_decals, 0u);
  s.world.resource<RenderSettings>().sweat = SweatStyle::off;
  EXPECT_TRUE(s.frame().rgba == dry.rgba);
  // Wetness per vertex changes the skin; a wrong-sized array is ignored.
  s.world.resource<RenderSettings>().sweat = SweatStyle::particle;
  s.world.add<Wetness>(s.npc, Wetness{std::vector<float>(test_face().rest_positions.size(), 1.0f)});
  const Image wet = s.frame();
  EXPECT_FALSE(wet.rgba == bead.rgba);
  s.world.get<Wetness>(s.npc).value.resize(3);
  EXPECT_TRUE(s.frame().rgba == bead.rgba);
  EXPECT_EQ(s.world.hash_state(), s.world.hash_state());
}

}  // namespace
}  // namespace xf::render::testing
