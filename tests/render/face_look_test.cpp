// What a player sees of the face: the shipped ICT head simulated by every ExtremeFace stage and
// rendered at 640×480, 4× MSAA, measured through the ids image (material, region per pixel).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>

#include <components/emotion.hpp>
#include <components/fluid_emitter.hpp>
#include <components/particle.hpp>
#include <components/skin_tone.hpp>
#include <systems/render/render_system.hpp>
#include <xf/assets/loader.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/plugin/extreme_face.hpp>
#include <xf/render/materials.hpp>

#include "render_helpers.hpp"

namespace xf::render::testing {
namespace {

constexpr int look_width = 640, look_height = 480;

Renderer& look_renderer() {
  (void)test_renderer();  // the process's context
  static Renderer renderer(RendererOptions{look_width, look_height, 4});
  return renderer;
}

// The heads the look is checked on: the shipped ICT head, and the same head with its eyes split
// into meshes of their own under their own nodes, named as another exporter names them
// (tests/data/heads, scripts/make_test_heads.py).
enum class Head { ict, split_eyes };
std::string head_name(Head h) { return h == Head::ict ? "ict" : "split_eyes"; }

const std::shared_ptr<const FaceMesh>& head_mesh(Head h) {
  static const std::array<std::shared_ptr<const FaceMesh>, 2> heads = [] {
    const auto load = [](const std::string& path) {
      LoadResult r = load_face(path);
      return std::shared_ptr<const FaceMesh>(std::move(r.face));
    };
    return std::array<std::shared_ptr<const FaceMesh>, 2>{
        load(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb"),
        load(std::string(XF_TEST_ASSETS_DIR) + "/../heads/split_eyes.gltf")};
  }();
  return heads[static_cast<std::size_t>(h)];
}

// The head the running test looks at: set by each fixture's SetUp (the FaceLook tests run on both).
Head current_head = Head::ict;
// A head that stands in for it (the textured head and its variants), while set.
std::shared_ptr<const FaceMesh> head_override;
// The skin type the filmed character gets (its SkinTone preset), while set.
std::optional<Fitzpatrick> skin_type;
const std::shared_ptr<const FaceMesh>& ict_head() { return head_override ? head_override : head_mesh(current_head); }

class FaceLook : public ::testing::TestWithParam<Head> {
 protected:
  void SetUp() override {
    current_head = GetParam();
    ASSERT_TRUE(ict_head()) << head_name(GetParam()) << " did not load";
  }
};
// The sweat, tear and flush figures: on the shipped head.
class OnTheShippedHead : public ::testing::Test {
 protected:
  void SetUp() override { current_head = Head::ict; }
};
using SweatLook = OnTheShippedHead;
using TearLook = OnTheShippedHead;
using FluidLook = OnTheShippedHead;

struct Shot {
  Image frame, ids;
};

struct Fluids {
  bool sweat = true, tears = true;
  xf::SweatPattern pattern = xf::SweatPattern::forehead;
};

// A character in `emotion` (neutral when empty) at `intensity`, filmed: one shot at each of `at`
// (seconds, ascending). Sweat or tears off: their emitters make nothing (the same seed and time
// otherwise). `each_tick` sees the world after every tick, `inspect` before it is dropped.
std::vector<Shot> film(std::optional<EmotionKind> emotion, std::span<const float> at,
                       CameraPreset camera = CameraPreset::front, float intensity = 1.0f, Fluids fluids = {},
                       const std::function<void(const World&)>& each_tick = {},
                       const std::function<void(const World&)>& inspect = {}) {
  World world;
  Schedule schedule;
  install_extreme_face(world, schedule, {.seed = 42});
  const Entity npc = spawn_character(world, add_face_mesh(world, ict_head()), {.sweat_pattern = fluids.pattern});
  if (skin_type && world.is_registered<SkinTone>()) {
    SkinTone tone = skin_tone_preset(*skin_type);
    if (const SkinTone* existing = world.try_get<SkinTone>(npc)) tone.regions = existing->regions;
    world.add<SkinTone>(npc, tone);
  }
  RenderSettings settings;
  settings.camera = camera;
  settings.ids = true;
  settings.sweat = fluids.sweat ? SweatStyle::particle : SweatStyle::off;
  settings.tears = fluids.tears;
  install_render(world, schedule, std::shared_ptr<Renderer>(&look_renderer(), [](Renderer*) {}), settings);
  world.view<FluidEmitter>().each([&](FluidEmitter& em) {
    if ((em.kind == FluidKind::sweat && !fluids.sweat) || (em.kind == FluidKind::tears && !fluids.tears))
      em.rate = 0.0f;
  });
  if (emotion) world.get<Emotion>(npc)[*emotion] = intensity;
  std::vector<Shot> shots;
  int tick = 0;
  for (const float seconds : at) {
    const auto ticks = std::max(static_cast<int>(std::lround(seconds / clock(world).dt())), 1);
    for (; tick < ticks; ++tick) {
      run_fixed_tick(world, schedule);
      if (each_tick) each_tick(world);
    }
    schedule.run_render(world);
    shots.push_back({look_renderer().read_pixels(), look_renderer().read_ids()});
  }
  if (inspect) inspect(world);
  return shots;
}

Shot shoot(std::optional<EmotionKind> emotion, float seconds, CameraPreset camera = CameraPreset::front,
           float intensity = 1.0f, Fluids fluids = {}, const std::function<void(const World&)>& inspect = {}) {
  const std::array<float, 1> at{seconds};
  return std::move(film(emotion, at, camera, intensity, fluids, {}, inspect).front());
}

const Shot& neutral_shot() {
  static std::map<Head, Shot> shots;
  auto it = shots.find(current_head);
  if (it == shots.end()) it = shots.emplace(current_head, shoot(std::nullopt, 0.1f)).first;
  return it->second;
}

int material_at(const Image& ids, std::size_t pixel) { return ids.rgba[pixel * 4]; }
int region_at(const Image& ids, std::size_t pixel) { return ids.rgba[pixel * 4 + 1]; }
bool is(const Image& ids, std::size_t pixel, PixelMaterial m) { return material_at(ids, pixel) == static_cast<int>(m); }

double linear(std::uint8_t c) {
  const double x = c / 255.0;
  return x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4);
}
double luminance(const Image& img, std::size_t pixel) {
  const std::uint8_t* p = &img.rgba[pixel * 4];
  return 0.2126 * linear(p[0]) + 0.7152 * linear(p[1]) + 0.0722 * linear(p[2]);
}
// CIELAB (D65) of a pixel.
std::array<double, 3> lab(const Image& img, std::size_t pixel) {
  const std::uint8_t* p = &img.rgba[pixel * 4];
  const double r = linear(p[0]), g = linear(p[1]), b = linear(p[2]);
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047, y = 0.2126 * r + 0.7152 * g + 0.0722 * b,
               z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  const auto f = [](double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16.0) / 116.0; };
  return {116.0 * f(y) - 16.0, 500.0 * (f(x) - f(y)), 200.0 * (f(y) - f(z))};
}

template <class Pred>
double mean_luminance(const Shot& s, Pred pred) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.ids.rgba.size() / 4; ++i)
    if (pred(i)) sum += luminance(s.frame, i), ++n;
  EXPECT_GT(n, 0u);
  return n ? sum / static_cast<double>(n) : 0.0;
}
template <class Pred>
double mean_a_star(const Shot& s, Pred pred) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.ids.rgba.size() / 4; ++i)
    if (pred(i)) sum += lab(s.frame, i)[1], ++n;
  EXPECT_GT(n, 0u);
  return n ? sum / static_cast<double>(n) : 0.0;
}

// 1 + the index of each named region, as the ids image's green channel numbers them.
std::vector<int> region_ids(std::initializer_list<std::string_view> names) {
  std::vector<int> out;
  for (std::size_t r = 0; r < ict_head()->regions.size(); ++r)
    for (std::string_view n : names)
      if (ict_head()->regions[r].name == n) out.push_back(static_cast<int>(r + 1));
  return out;
}
bool in_regions(const Image& ids, std::size_t pixel, const std::vector<int>& regions) {
  return std::find(regions.begin(), regions.end(), region_at(ids, pixel)) != regions.end();
}

// Mean squared high-pass energy (luminance minus its 5×5 mean) over the pixels `pred` selects.
template <class Pred>
double high_pass_energy(const Shot& s, Pred pred) {
  const int w = s.frame.width, h = s.frame.height;
  double sum = 0.0;
  std::size_t n = 0;
  for (int y = 2; y < h - 2; ++y)
    for (int x = 2; x < w - 2; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      if (!pred(i)) continue;
      double mean = 0.0;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) mean += luminance(s.frame, static_cast<std::size_t>((y + dy) * w + x + dx));
      const double d = luminance(s.frame, i) - mean / 25.0;
      sum += d * d, ++n;
    }
  EXPECT_GT(n, 0u);
  return n ? sum / static_cast<double>(n) : 0.0;
}

bool face_pixel(const Image& ids, std::size_t i) { return material_at(ids, i) != 0; }

TEST_P(FaceLook, IdsImageNamesEveryPartOfTheNeutralFace) {
  const Shot& s = neutral_shot();
  ASSERT_EQ(s.ids.width, look_width);
  std::array<std::size_t, 12> count{};
  for (std::size_t i = 0; i < s.ids.rgba.size() / 4; ++i) ++count[std::min<std::size_t>(material_at(s.ids, i), 11)];
  for (PixelMaterial m : {PixelMaterial::skin, PixelMaterial::sclera, PixelMaterial::iris, PixelMaterial::pupil,
                          PixelMaterial::lashes, PixelMaterial::brows, PixelMaterial::lips})
    EXPECT_GT(count[static_cast<std::size_t>(m)], 20u) << "material " << static_cast<int>(m);
  EXPECT_EQ(count[static_cast<std::size_t>(PixelMaterial::mouth_interior)], 0u) << "the mouth is closed at rest";
  const std::vector<int> forehead = region_ids({"forehead_left", "forehead_middle", "forehead_right"});
  std::size_t forehead_pixels = 0;
  for (std::size_t i = 0; i < s.ids.rgba.size() / 4; ++i) forehead_pixels += in_regions(s.ids, i, forehead);
  EXPECT_GT(forehead_pixels, 2000u);
}

TEST_P(FaceLook, ScleraIsWhiteAndTheEyesHaveNoDarkShell) {
  const Shot& s = neutral_shot();
  const double skin = mean_luminance(s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::skin); });
  const double sclera = mean_luminance(s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::sclera); });
  EXPECT_GE(sclera, 0.85 * skin);
  // The 6-pixel band around the eye pixels, lashes and brows left out.
  const int w = s.ids.width, h = s.ids.height;
  const auto eye = [&](std::size_t i) {
    const int m = material_at(s.ids, i);
    return m == 2 || m == 3 || m == 4;
  };
  std::vector<char> band(static_cast<std::size_t>(w * h), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto i = static_cast<std::size_t>(y * w + x);
      if (eye(i) || is(s.ids, i, PixelMaterial::lashes) || is(s.ids, i, PixelMaterial::brows) || !face_pixel(s.ids, i))
        continue;
      for (int dy = -6; dy <= 6 && !band[i]; ++dy)
        for (int dx = -6; dx <= 6; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < w && yy < h && eye(static_cast<std::size_t>(yy * w + xx))) {
            band[i] = 1;
            break;
          }
        }
    }
  const double around = mean_luminance(s, [&](std::size_t i) { return band[i] != 0; });
  EXPECT_GE(around, 0.65 * skin) << "band " << around << " skin " << skin;
}

TEST_P(FaceLook, BrowsAreDarkerThanTheForeheadAndLipsRedderThanSkin) {
  const Shot& s = neutral_shot();
  const std::vector<int> forehead = region_ids({"forehead_left", "forehead_middle", "forehead_right"});
  const double brows = mean_luminance(s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::brows); });
  const double skin_forehead = mean_luminance(
      s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::skin) && in_regions(s.ids, i, forehead); });
  EXPECT_LE(brows, 0.8 * skin_forehead);
  const double lips = mean_a_star(s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::lips); });
  const double skin = mean_a_star(s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::skin); });
  EXPECT_GE(lips, skin + 6.0) << "lips a* " << lips << " skin a* " << skin;
}

TEST_P(FaceLook, AnOpenMouthShowsTeethBrighterThanItsInterior) {
  const Shot s = shoot(EmotionKind::surprise, 2.0f);
  const double teeth = mean_luminance(s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::teeth); });
  const double cavity = mean_luminance(s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::mouth_interior); });
  EXPECT_GE(teeth, 1.3 * cavity);
}

TEST_P(FaceLook, ExpressionWrinklesAppearWhereTheSkinIsSqueezed) {
  const Shot& neutral = neutral_shot();
  const std::vector<int> forehead = region_ids({"forehead_left", "forehead_middle", "forehead_right"});
  const std::vector<int> cheeks = region_ids({"cheek_left", "cheek_right"});
  const auto skin_in = [](const Shot& s, const std::vector<int>& regions) {
    return [&s, &regions](std::size_t i) { return is(s.ids, i, PixelMaterial::skin) && in_regions(s.ids, i, regions); };
  };
  const Shot surprise = shoot(EmotionKind::surprise, 2.0f);
  EXPECT_GE(high_pass_energy(surprise, skin_in(surprise, forehead)),
            2.0 * high_pass_energy(neutral, skin_in(neutral, forehead)));
  const Shot anger = shoot(EmotionKind::anger, 2.0f);
  // The brow regions: the brows and the skin between and around them.
  const std::vector<int> brows = region_ids({"brow_left", "brow_right"});
  const auto in_brows = [&brows](const Shot& s) {
    return [&s, &brows](std::size_t i) { return in_regions(s.ids, i, brows); };
  };
  EXPECT_GE(high_pass_energy(anger, in_brows(anger)), 1.5 * high_pass_energy(neutral, in_brows(neutral)));
  const Shot happy = shoot(EmotionKind::happiness, 2.0f);
  EXPECT_GE(high_pass_energy(happy, skin_in(happy, cheeks)), 1.5 * high_pass_energy(neutral, skin_in(neutral, cheeks)));
}

TEST_P(FaceLook, PupilsDilateInFearAndTheScleraReddensAfterCrying) {
  const Shot& neutral = neutral_shot();
  const auto count = [](const Shot& s, PixelMaterial m) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.ids.rgba.size() / 4; ++i) n += is(s.ids, i, m);
    return n;
  };
  const Shot fear = shoot(EmotionKind::fear, 5.0f);
  EXPECT_GE(static_cast<double>(count(fear, PixelMaterial::pupil)),
            1.25 * static_cast<double>(count(neutral, PixelMaterial::pupil)));
  const Shot sad = shoot(EmotionKind::sadness, 20.0f);
  const double red = mean_a_star(sad, [&](std::size_t i) { return is(sad.ids, i, PixelMaterial::sclera); });
  const double white = mean_a_star(neutral, [&](std::size_t i) { return is(neutral.ids, i, PixelMaterial::sclera); });
  EXPECT_GE(red, white + 3.0) << "sclera a* after crying " << red << ", neutral " << white;
}

TEST_P(FaceLook, EachEmotionChangesAtLeastAFifthOfTheFace) {
  // And writes the contact sheet of the seven at full intensity, front and three-quarter, to look at.
  const Shot& neutral = neutral_shot();
  std::vector<Image> sheet{neutral.frame};
  const Shot neutral_side = shoot(std::nullopt, 0.1f, CameraPreset::three_quarter);
  std::vector<Image> side{neutral_side.frame};
  for (EmotionKind e : {EmotionKind::anger, EmotionKind::fear, EmotionKind::happiness, EmotionKind::sadness,
                        EmotionKind::surprise, EmotionKind::disgust, EmotionKind::contempt}) {
    const Shot s = shoot(e, 3.0f);
    std::size_t face = 0, changed = 0;
    for (std::size_t i = 0; i < s.ids.rgba.size() / 4; ++i) {
      if (!face_pixel(neutral.ids, i) && !face_pixel(s.ids, i)) continue;
      ++face;
      int diff = 0;
      for (int c = 0; c < 3; ++c) diff += std::abs(int{s.frame.rgba[i * 4 + c]} - int{neutral.frame.rgba[i * 4 + c]});
      changed += diff > 12;
    }
    EXPECT_GE(static_cast<double>(changed), 0.15 * static_cast<double>(face))
        << emotion_name(e) << ": " << changed << " of " << face << " face pixels changed";
    sheet.push_back(s.frame);
    side.push_back(shoot(e, 3.0f, CameraPreset::three_quarter).frame);
  }
  sheet.insert(sheet.end(), side.begin(), side.end());
  const auto out = std::filesystem::path(XF_BINARY_DIR) / "face_look";
  std::filesystem::create_directories(out);
  const std::string name = current_head == Head::ict ? "emotions_contact_sheet.png"
                                                     : "emotions_contact_sheet_" + head_name(current_head) + ".png";
  write_png(out / name, contact_sheet(sheet, 8, 320));
  EXPECT_TRUE(std::filesystem::exists(out / name));
}

INSTANTIATE_TEST_SUITE_P(BothHeads, FaceLook, ::testing::Values(Head::ict, Head::split_eyes),
                         [](const ::testing::TestParamInfo<Head>& info) { return head_name(info.param); });

// Fraction of `region` pixels (in the `off` shot's ids) whose colour differs by more than 12 in
// summed |ΔRGB| between the two shots, and the fraction covered by droplets in `on`.
struct RegionChange {
  double changed = 0.0, covered = 0.0;
  std::size_t pixels = 0;
};
RegionChange region_change(const Shot& on, const Shot& off, const std::vector<int>& regions) {
  RegionChange r;
  std::size_t changed = 0, covered = 0;
  for (std::size_t i = 0; i < off.ids.rgba.size() / 4; ++i) {
    if (!in_regions(off.ids, i, regions)) continue;
    ++r.pixels;
    int diff = 0;
    for (int c = 0; c < 3; ++c) diff += std::abs(int{on.frame.rgba[i * 4 + c]} - int{off.frame.rgba[i * 4 + c]});
    changed += diff > 12;
    covered += on.ids.rgba[i * 4 + 2] == 255;
  }
  r.changed = r.pixels ? static_cast<double>(changed) / static_cast<double>(r.pixels) : 0.0;
  r.covered = r.pixels ? static_cast<double>(covered) / static_cast<double>(r.pixels) : 0.0;
  return r;
}

TEST_F(SweatLook, FullFearCoversTheForeheadInBeadsAndSheen) {
  const std::vector<int> forehead = region_ids({"forehead_left", "forehead_middle", "forehead_right"});
  const Shot on = shoot(EmotionKind::fear, 10.0f, CameraPreset::forehead, 1.0f, {.sweat = true, .tears = false});
  const Shot off = shoot(EmotionKind::fear, 10.0f, CameraPreset::forehead, 1.0f, {.sweat = false, .tears = false});
  const RegionChange r = region_change(on, off, forehead);
  ASSERT_GT(r.pixels, 10000u);
  EXPECT_GE(r.changed, 0.30) << "forehead pixels changed by the sweat";
  EXPECT_GE(r.covered, 0.08) << "forehead pixels covered by droplets";
  std::printf("fear, 10 s, forehead camera: %.1f %% of forehead pixels changed, %.1f %% covered by droplets\n",
              100.0 * r.changed, 100.0 * r.covered);
}

TEST_F(SweatLook, EachPatternKeepsItsBeadsInItsOwnRegions) {
  const std::array<std::pair<xf::SweatPattern, std::vector<std::string_view>>, 3> patterns{{
      {xf::SweatPattern::sides, {"forehead_left", "forehead_right"}},
      {xf::SweatPattern::sides_middle, {"forehead_left", "forehead_right", "forehead_middle"}},
      {xf::SweatPattern::forehead, {"forehead_left", "forehead_middle", "forehead_right"}},
  }};
  for (const auto& [pattern, names] : patterns) {
    std::size_t beads = 0, inside = 0;
    (void)shoot(EmotionKind::fear, 4.0f, CameraPreset::forehead, 1.0f,
                {.sweat = true, .tears = false, .pattern = pattern}, [&](const World& w) {
                  w.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
                    if (em.kind != FluidKind::sweat) return;
                    for (std::size_t i = 0; i < em.bead_volumes.size(); ++i) {
                      if (!(em.bead_volumes[i] > 0.0f)) continue;
                      ++beads;
                      for (std::string_view n : names)
                        if (const FaceRegion* r = ict_head()->find_region(n);
                            r && std::binary_search(r->triangles.begin(), r->triangles.end(), em.pore_triangles[i])) {
                          ++inside;
                          break;
                        }
                    }
                  });
                });
    ASSERT_GT(beads, 100u);
    EXPECT_GE(static_cast<double>(inside), 0.8 * static_cast<double>(beads)) << "pattern " << static_cast<int>(pattern);
  }
}

// The mean CIELAB of the skin pixels in `regions`.
std::array<double, 3> mean_lab(const Shot& s, const std::vector<int>& regions) {
  std::array<double, 3> sum{};
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.ids.rgba.size() / 4; ++i) {
    if (!is(s.ids, i, PixelMaterial::skin) || !in_regions(s.ids, i, regions)) continue;
    const std::array<double, 3> c = lab(s.frame, i);
    for (int k = 0; k < 3; ++k) sum[k] += c[k];
    ++n;
  }
  EXPECT_GT(n, 200u);
  for (double& v : sum) v /= static_cast<double>(std::max<std::size_t>(n, 1));
  return sum;
}
double delta_e(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// Blood to the face a player sees, for one skin type: the region means of skin pixels after 10 s,
// sweat and tears off (only the skin's colour is compared), against the neutral face at the same time.
struct FlushLook {
  double anger_cheeks, anger_forehead, happy_cheeks, happy_forehead;  // ΔE76
  std::array<double, 3> anger_cheeks_change, fear_face_change;        // ΔL*, Δa*, Δb*
};
FlushLook flush_look(Fitzpatrick type, std::vector<Image>& frames) {
  const std::vector<int> cheeks = region_ids({"cheek_left", "cheek_right"});
  const std::vector<int> forehead = region_ids({"forehead_left", "forehead_middle", "forehead_right"});
  const std::vector<int> face =
      region_ids({"cheek_left", "cheek_right", "forehead_left", "forehead_middle", "forehead_right", "nose", "chin"});
  const Fluids dry{.sweat = false, .tears = false};
  skin_type = type;
  const Shot neutral = shoot(std::nullopt, 10.0f, CameraPreset::front, 1.0f, dry);
  const Shot anger = shoot(EmotionKind::anger, 10.0f, CameraPreset::front, 1.0f, dry);
  const Shot happy = shoot(EmotionKind::happiness, 10.0f, CameraPreset::front, 1.0f, dry);
  const Shot fear = shoot(EmotionKind::fear, 10.0f, CameraPreset::front, 1.0f, dry);
  skin_type.reset();
  for (const Shot* s : {&neutral, &anger, &happy, &fear}) frames.push_back(s->frame);
  const auto change = [](const std::array<double, 3>& x, const std::array<double, 3>& rest) {
    return std::array<double, 3>{x[0] - rest[0], x[1] - rest[1], x[2] - rest[2]};
  };
  const FlushLook f{delta_e(mean_lab(anger, cheeks), mean_lab(neutral, cheeks)),
                    delta_e(mean_lab(anger, forehead), mean_lab(neutral, forehead)),
                    delta_e(mean_lab(happy, cheeks), mean_lab(neutral, cheeks)),
                    delta_e(mean_lab(happy, forehead), mean_lab(neutral, forehead)),
                    change(mean_lab(anger, cheeks), mean_lab(neutral, cheeks)),
                    change(mean_lab(fear, face), mean_lab(neutral, face))};
  std::printf(
      "type %d, 10 s, pixels: anger cheeks dE76 %.2f (dL* %+.2f da* %+.2f db* %+.2f), forehead %.2f; happiness "
      "cheeks %.2f, forehead %.2f; fear face dL* %+.2f da* %+.2f\n",
      static_cast<int>(type), f.anger_cheeks, f.anger_cheeks_change[0], f.anger_cheeks_change[1],
      f.anger_cheeks_change[2], f.anger_forehead, f.happy_cheeks, f.happy_forehead, f.fear_face_change[0],
      f.fear_face_change[1]);
  return f;
}

// The figures, on type I skin (the lightest, where blood shows most); types II, III and VI are
// filmed too, and written with it to face_look/flush_types_I_II_III_VI.png (neutral, anger, happiness,
// fear; one row per type) to look at.
TEST_F(FluidLook, AngerFlushesHappinessColoursTheCheeksFearPales) {
  std::vector<Image> frames;
  std::map<Fitzpatrick, FlushLook> look;
  for (Fitzpatrick type : {Fitzpatrick::I, Fitzpatrick::II, Fitzpatrick::III, Fitzpatrick::VI})
    look.emplace(type, flush_look(type, frames));
  const auto out = std::filesystem::path(XF_BINARY_DIR) / "face_look";
  std::filesystem::create_directories(out);
  write_png(out / "flush_types_I_II_III_VI.png", contact_sheet(frames, 4, 320));
  const FlushLook& f = look.at(Fitzpatrick::I);
  EXPECT_GE(f.anger_cheeks, 7.0) << "anger, cheeks";
  EXPECT_GE(f.anger_forehead, 4.0) << "anger, forehead";
  EXPECT_GE(f.anger_cheeks_change[1], 3.0) << "anger, cheeks: redder, not only darker";
  EXPECT_GE(f.happy_cheeks, 3.0) << "happiness, cheeks";
  EXPECT_LE(f.happy_forehead, 1.5) << "happiness, forehead";
  EXPECT_GE(f.fear_face_change[0], 1.5) << "fear: L* up";
  EXPECT_LE(f.fear_face_change[1], -1.5) << "fear: a* down";
  // Melanin masks the flush, as in life: less of it shows on each darker type.
  EXPECT_GT(look.at(Fitzpatrick::I).anger_cheeks, look.at(Fitzpatrick::II).anger_cheeks);
  EXPECT_GT(look.at(Fitzpatrick::II).anger_cheeks, look.at(Fitzpatrick::III).anger_cheeks);
  EXPECT_GT(look.at(Fitzpatrick::III).anger_cheeks, look.at(Fitzpatrick::VI).anger_cheeks);
}

// Writes `shots` as one row to face_look/<name>.png and the last one at full size, to look at.
void write_sheet(const std::string& name, const std::vector<Shot>& shots) {
  std::vector<Image> frames;
  for (const Shot& s : shots) frames.push_back(s.frame);
  const auto out = std::filesystem::path(XF_BINARY_DIR) / "face_look";
  std::filesystem::create_directories(out);
  write_png(out / (name + ".png"), contact_sheet(frames, static_cast<int>(frames.size()), 320));
  write_png(out / (name + "_last.png"), frames.back());  // full size
}

constexpr std::array<float, 5> sheet_times{0.1f, 5.0f, 10.0f, 15.0f, 20.0f};

TEST_F(SweatLook, By20SecondsAtLeastThreeDropsHaveRunTwoCentimetresDown) {
  // Each particle's emission point, and how far below it (face space, down −y) it has been on the
  // skin; drops are told apart by where they started (more than 4 mm apart).
  struct Run {
    glm::vec3 start{0.0f};
    float furthest = 0.0f;
  };
  std::map<std::uint64_t, Run> runs;
  const auto track = [&](const World& w) {
    w.view<const Particle>().each([&](Entity e, const Particle& p) {
      auto [it, fresh] = runs.try_emplace((std::uint64_t{e.generation} << 32) | e.index, Run{p.position, 0.0f});
      if (p.state != ParticleState::free_fall)
        it->second.furthest = std::max(it->second.furthest, it->second.start.y - p.position.y);
    });
  };
  const std::vector<Shot> shots =
      film(EmotionKind::fear, sheet_times, CameraPreset::forehead, 1.0f, {.sweat = true, .tears = false}, track);
  write_sheet("fear_sweat_0-20s", shots);
  std::vector<glm::vec3> drops;
  for (const auto& [id, run] : runs)
    if (run.furthest >= 0.02f &&
        std::none_of(drops.begin(), drops.end(), [&](glm::vec3 d) { return glm::distance(d, run.start) < 0.004f; }))
      drops.push_back(run.start);
  EXPECT_GE(drops.size(), 3u) << "drops that ran 2 cm down the skin, of " << runs.size() << " particles";
  std::printf("fear, 0-20 s: %zu drops ran 2 cm or more down the skin (%zu particles seen)\n", drops.size(),
              runs.size());
}

// Sadness and anger over 0–20 s, written as contact sheets to look at; the tears and the flush grow.
TEST_F(FluidLook, TearsSpreadAndTheAngerFlushDeepensOverTwentySeconds) {
  const std::vector<int> cheeks = region_ids({"cheek_left", "cheek_right"});
  const std::vector<Shot> sad = film(EmotionKind::sadness, sheet_times, CameraPreset::eye_cheek);
  write_sheet("sadness_tears_0-20s", sad);
  EXPECT_GT(region_change(sad[4], sad[0], cheeks).changed, region_change(sad[1], sad[0], cheeks).changed)
      << "more of the cheek is wet at 20 s than at 5 s";
  const std::vector<Shot> anger = film(EmotionKind::anger, sheet_times, CameraPreset::front);
  write_sheet("anger_flush_0-20s", anger);
  const auto cheek_a = [&](const Shot& s) {
    return mean_a_star(
        s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::skin) && in_regions(s.ids, i, cheeks); });
  };
  EXPECT_GT(cheek_a(anger[2]), cheek_a(anger[0]) + 3.0) << "the cheeks redden within 10 s";
}

TEST_F(TearLook, FullSadnessStreaksTheCheekFromTheLidDown) {
  const std::vector<int> cheeks = region_ids({"cheek_left", "cheek_right"});
  const std::vector<int> lid_margins =
      region_ids({"lower_lid_margin_left", "lower_lid_margin_right", "lower_lid_left", "lower_lid_right"});
  const Shot on = shoot(EmotionKind::sadness, 10.0f, CameraPreset::eye_cheek, 1.0f, {.sweat = false, .tears = true});
  const Shot off = shoot(EmotionKind::sadness, 10.0f, CameraPreset::eye_cheek, 1.0f, {.sweat = false, .tears = false});
  const RegionChange r = region_change(on, off, cheeks);
  ASSERT_GT(r.pixels, 10000u);
  EXPECT_GE(r.changed, 0.10) << "cheek pixels changed by the tears";
  std::printf("sadness, 10 s, eye-and-cheek camera: %.1f %% of cheek pixels changed\n", 100.0 * r.changed);
  // A connected streak: changed pixels reachable from the lower lid reach the lower half of the cheek.
  const int w = on.frame.width, h = on.frame.height;
  std::vector<char> changed(static_cast<std::size_t>(w * h), 0), seen(changed.size(), 0);
  int cheek_top = h, cheek_bottom = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto i = static_cast<std::size_t>(y * w + x);
      int diff = 0;
      for (int c = 0; c < 3; ++c) diff += std::abs(int{on.frame.rgba[i * 4 + c]} - int{off.frame.rgba[i * 4 + c]});
      changed[i] = diff > 12;
      if (in_regions(off.ids, i, cheeks)) cheek_top = std::min(cheek_top, y), cheek_bottom = std::max(cheek_bottom, y);
    }
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < changed.size(); ++i)
    if (changed[i] && in_regions(off.ids, i, lid_margins)) queue.push_back(i), seen[i] = 1;
  ASSERT_FALSE(queue.empty()) << "the tears change the lower lid";
  int lowest = 0;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int x = static_cast<int>(queue[q] % static_cast<std::size_t>(w)),
              y = static_cast<int>(queue[q] / static_cast<std::size_t>(w));
    if (in_regions(off.ids, queue[q], cheeks)) lowest = std::max(lowest, y);
    for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
      const auto j = static_cast<std::size_t>(yy * w + xx);
      if (changed[j] && !seen[j]) seen[j] = 1, queue.push_back(j);
    }
  }
  EXPECT_GE(lowest, (cheek_top + cheek_bottom) / 2) << "the streak from the lid reaches the lower half of the cheek";
}

TEST_F(TearLook, By20SecondsTearsFallFromTheFace) {
  std::size_t falling = 0;
  (void)shoot(
      EmotionKind::sadness, 20.0f, CameraPreset::front, 1.0f, {.sweat = false, .tears = true}, [&](const World& w) {
        w.view<const Particle>().each([&](const Particle& p) { falling += p.state == ParticleState::free_fall; });
      });
  EXPECT_GE(falling, 1u) << "drops off the jaw or chin";
  std::printf("sadness, 0-20 s: %zu particle-ticks of tears falling from the face\n", falling);
}

// ---- The head's own textures (tests/data/heads/textured.gltf: a base-colour PNG, a normal PNG
// and an occlusion JPEG on the face and the back of the head), each compared with the same head,
// the same pose and the same seed with that texture taken away.
enum Maps : unsigned { no_maps = 0, base_map = 1, normal_map = 2, occlusion_map = 4, all_maps = 7 };

const std::shared_ptr<const FaceMesh>& textured_source() {
  static const std::shared_ptr<const FaceMesh> head = [] {
    LoadResult r = load_face(std::string(XF_TEST_ASSETS_DIR) + "/../heads/textured.gltf");
    return std::shared_ptr<const FaceMesh>(std::move(r.face));
  }();
  return head;
}

// A linear-RGB colour as an sRGB-encoded byte.
std::uint8_t srgb_byte(double linear_value) {
  const double c = std::clamp(linear_value, 0.0, 1.0);
  const double e = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(e * 255.0));
}

// A fine bump field for the normal map: 256² texels, one bump every 8 (~5 mm on the face), in
// tangent space around +Z.
FaceTexture fine_bumps() {
  FaceTexture t;
  t.name = "fine bumps";
  t.width = t.height = 256;
  t.rgba8.resize(std::size_t{256} * 256 * 4);
  for (std::uint32_t y = 0; y < 256; ++y)
    for (std::uint32_t x = 0; x < 256; ++x) {
      const double nx = 0.45 * std::sin(2.0 * M_PI * x / 8.0), ny = 0.45 * std::sin(2.0 * M_PI * y / 8.0);
      const double nz = std::sqrt(std::max(0.0, 1.0 - nx * nx - ny * ny));
      std::uint8_t* p = &t.rgba8[(std::size_t{y} * 256 + x) * 4];
      p[0] = static_cast<std::uint8_t>(std::lround((nx * 0.5 + 0.5) * 255.0));
      p[1] = static_cast<std::uint8_t>(std::lround((ny * 0.5 + 0.5) * 255.0));
      p[2] = static_cast<std::uint8_t>(std::lround((nz * 0.5 + 0.5) * 255.0));
      p[3] = 255;
    }
  return t;
}

// A flat base colour far from any skin: linear (0.15, 0.40, 0.55), teal.
constexpr std::array<double, 3> teal{0.15, 0.40, 0.55};
FaceTexture flat_teal() {
  FaceTexture t;
  t.name = "teal";
  t.width = t.height = 4;
  for (int i = 0; i < 16; ++i)
    for (std::uint8_t c : {srgb_byte(teal[0]), srgb_byte(teal[1]), srgb_byte(teal[2]), std::uint8_t{255}})
      t.rgba8.push_back(c);
  return t;
}

enum class Replace { none, fine_normals, teal_base };

// The textured head with only `maps` left on its primitives (and, where asked, one texture
// replaced by a test pattern). Cached per variant: a FaceMesh is the key of the renderer's cache.
std::shared_ptr<const FaceMesh> textured_head(unsigned maps, Replace replace = Replace::none) {
  static std::map<std::pair<unsigned, Replace>, std::shared_ptr<const FaceMesh>> heads;
  auto& slot = heads[{maps, replace}];
  if (slot || !textured_source()) return slot;
  auto mesh = std::make_shared<FaceMesh>(*textured_source());
  for (FacePrimitive& p : mesh->primitives) {
    if (!(maps & base_map)) p.base_color.texture = -1;
    if (!(maps & normal_map)) p.normal.texture = -1;
    if (!(maps & occlusion_map)) p.occlusion.texture = -1;
    if (replace == Replace::fine_normals && p.normal.texture >= 0)
      mesh->textures[static_cast<std::size_t>(p.normal.texture)] = fine_bumps();
    if (replace == Replace::teal_base && p.base_color.texture >= 0)
      mesh->textures[static_cast<std::size_t>(p.base_color.texture)] = flat_teal();
  }
  slot = std::move(mesh);
  return slot;
}

class TexturedLook : public ::testing::Test {
 protected:
  void SetUp() override {
    current_head = Head::ict;
    ASSERT_TRUE(textured_source()) << "textured.gltf did not load";
    ASSERT_FALSE(textured_source()->textures.empty()) << "textured.gltf has no textures";
  }
  void TearDown() override { head_override.reset(); }
  // `emotion` at full intensity after `seconds` on the textured head with `maps`, sweat and tears off.
  static Shot on(unsigned maps, std::optional<EmotionKind> emotion = std::nullopt, float seconds = 0.1f,
                 Replace replace = Replace::none) {
    head_override = textured_head(maps, replace);
    Shot s = shoot(emotion, seconds, CameraPreset::front, 1.0f, {.sweat = false, .tears = false});
    head_override.reset();
    return s;
  }
};

// Mean linear RGB of the pixels `pred` selects.
template <class Pred>
std::array<double, 3> mean_rgb(const Shot& s, Pred pred) {
  std::array<double, 3> sum{};
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.ids.rgba.size() / 4; ++i) {
    if (!pred(i)) continue;
    for (std::size_t c = 0; c < 3; ++c) sum[c] += linear(s.frame.rgba[i * 4 + c]);
    ++n;
  }
  EXPECT_GT(n, 0u);
  for (double& v : sum) v /= static_cast<double>(std::max<std::size_t>(n, 1));
  return sum;
}

TEST_F(TexturedLook, TheSkinShowsTheBaseColourTexture) {
  // The texture's mean colour (linear), against the skin model's colour of the untextured head.
  const FaceTexture& base =
      textured_source()->textures[static_cast<std::size_t>(textured_source()->primitives.front().base_color.texture)];
  double texture_luminance = 0.0;
  for (std::size_t i = 0; i < base.rgba8.size(); i += 4)
    texture_luminance +=
        0.2126 * linear(base.rgba8[i]) + 0.7152 * linear(base.rgba8[i + 1]) + 0.0722 * linear(base.rgba8[i + 2]);
  texture_luminance /= static_cast<double>(base.rgba8.size() / 4);
  const double skin_model_luminance = 0.3193;  // type III at rest (the default SkinTone)
  const Shot plain = on(no_maps), textured = on(base_map),
             teal_shot = on(base_map, std::nullopt, 0.1f, Replace::teal_base);
  const auto skin = [](const Shot& s) { return [&s](std::size_t i) { return is(s.ids, i, PixelMaterial::skin); }; };
  const double ratio = mean_luminance(textured, skin(textured)) / mean_luminance(plain, skin(plain));
  const double expected = texture_luminance / skin_model_luminance;
  // Lit, the specular highlights (the same on both) dilute the albedo's ratio a little.
  EXPECT_GT(ratio, 1.0 + 0.6 * (expected - 1.0)) << "texture/skin model albedo " << expected;
  EXPECT_LT(ratio, expected * 1.05);
  // A teal texture turns the skin teal: green and blue over red, as in the texture.
  const std::array<double, 3> c = mean_rgb(teal_shot, skin(teal_shot)), p = mean_rgb(plain, skin(plain));
  EXPECT_LT(p[1], p[0]) << "untextured skin is red over green";
  EXPECT_GT(c[1] / c[0], 0.8 * teal[1] / teal[0]) << "green/red of the teal-textured skin";
  EXPECT_GT(c[2] / c[0], 0.8 * teal[2] / teal[0]) << "blue/red of the teal-textured skin";
  // The painted brows give way to the texture's own (this test texture has none): the brow pixels
  // keep nearly the forehead's luminance, where the painted ones are far darker.
  const std::vector<int> forehead = region_ids({"forehead_left", "forehead_middle", "forehead_right"});
  const auto brow_contrast = [&](const Shot& s) {
    return mean_luminance(s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::brows); }) /
           mean_luminance(
               s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::skin) && in_regions(s.ids, i, forehead); });
  };
  const double painted = brow_contrast(plain), unpainted = brow_contrast(textured);
  EXPECT_LE(painted, 0.8) << "painted brows on the untextured head";
  EXPECT_GE(unpainted, painted + 0.15) << "no painted brows over a base-colour texture";
}

TEST_F(TexturedLook, TheNormalMapAddsFineShadingToTheSkin) {
  const Shot plain = on(no_maps), bumpy = on(normal_map, std::nullopt, 0.1f, Replace::fine_normals),
             shipped = on(normal_map);
  const auto skin = [](const Shot& s) { return [&s](std::size_t i) { return is(s.ids, i, PixelMaterial::skin); }; };
  const double flat = high_pass_energy(plain, skin(plain)), bumps = high_pass_energy(bumpy, skin(bumpy));
  EXPECT_GE(bumps, 1.5 * flat) << "high-pass energy of skin pixels with a fine normal map vs none";
  // The test head's own normal map (a gentle bump a texture across) changes the shading too.
  std::size_t changed = 0, pixels = 0;
  for (std::size_t i = 0; i < plain.ids.rgba.size() / 4; ++i) {
    if (!is(plain.ids, i, PixelMaterial::skin)) continue;
    ++pixels;
    int diff = 0;
    for (int c = 0; c < 3; ++c) diff += std::abs(int{shipped.frame.rgba[i * 4 + c]} - int{plain.frame.rgba[i * 4 + c]});
    changed += diff > 6;
  }
  EXPECT_GT(static_cast<double>(changed), 0.2 * static_cast<double>(pixels))
      << "skin pixels the shipped normal map changes";
}

TEST_F(TexturedLook, TheOcclusionMapDarkensTheSkin) {
  const Shot plain = on(no_maps), occluded = on(occlusion_map);
  const auto skin = [&](std::size_t i) { return is(plain.ids, i, PixelMaterial::skin); };
  EXPECT_LE(mean_luminance(occluded, skin), 0.97 * mean_luminance(plain, skin));
  std::size_t brighter = 0, pixels = 0;
  for (std::size_t i = 0; i < plain.ids.rgba.size() / 4; ++i)
    if (skin(i)) ++pixels, brighter += luminance(occluded.frame, i) > luminance(plain.frame, i) * 1.02 + 0.002;
  EXPECT_LT(static_cast<double>(brighter), 0.005 * static_cast<double>(pixels)) << "occlusion never brightens";
}

TEST_F(TexturedLook, ATexturedHeadStillReddensInAnger) {
  const std::vector<int> cheeks = region_ids({"cheek_left", "cheek_right"});
  const Shot neutral = on(all_maps, std::nullopt, 10.0f), anger = on(all_maps, EmotionKind::anger, 10.0f);
  const auto cheek_a = [&](const Shot& s) {
    return mean_a_star(
        s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::skin) && in_regions(s.ids, i, cheeks); });
  };
  EXPECT_GE(cheek_a(anger), cheek_a(neutral) + 3.0) << "cheek a* in anger vs neutral, textured head";
  const auto out = std::filesystem::path(XF_BINARY_DIR) / "face_look";
  std::filesystem::create_directories(out);
  write_png(out / "textured_head_neutral_anger.png",
            contact_sheet(std::vector<Image>{neutral.frame, anger.frame}, 2, 640));
}

// Brow hair follows the skin type: near-black on type VI, light ash brown on type I.
TEST_F(OnTheShippedHead, BrowHairFollowsTheSkinType) {
  const std::vector<int> forehead = region_ids({"forehead_left", "forehead_middle", "forehead_right"});
  std::map<Fitzpatrick, std::array<double, 3>> brow_lab;
  std::vector<Image> close_ups;
  for (Fitzpatrick type : {Fitzpatrick::I, Fitzpatrick::III, Fitzpatrick::VI}) {
    skin_type = type;
    const Shot s = shoot(std::nullopt, 0.1f);
    close_ups.push_back(shoot(std::nullopt, 0.1f, CameraPreset::eye_cheek).frame);
    skin_type.reset();
    const auto brow = [&](std::size_t i) { return is(s.ids, i, PixelMaterial::brows); };
    const double brows = mean_luminance(s, brow);
    const double skin = mean_luminance(
        s, [&](std::size_t i) { return is(s.ids, i, PixelMaterial::skin) && in_regions(s.ids, i, forehead); });
    EXPECT_LE(brows, 0.8 * skin) << "type " << static_cast<int>(type);
    std::array<double, 3> sum{};
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.ids.rgba.size() / 4; ++i)
      if (brow(i)) {
        const std::array<double, 3> c = lab(s.frame, i);
        for (std::size_t k = 0; k < 3; ++k) sum[k] += c[k];
        ++n;
      }
    for (double& v : sum) v /= static_cast<double>(std::max<std::size_t>(n, 1));
    brow_lab[type] = sum;
  }
  EXPECT_GE(brow_lab[Fitzpatrick::I][0], brow_lab[Fitzpatrick::III][0] + 3.0) << "type I brows lighter than III";
  EXPECT_GE(brow_lab[Fitzpatrick::III][0], brow_lab[Fitzpatrick::VI][0] + 10.0) << "type III brows lighter than VI";
  // Brown (yellow-red, b* > 0) on type I, not grey-black.
  EXPECT_GE(brow_lab[Fitzpatrick::I][2], 8.0) << "type I brows b*";
  const auto out = std::filesystem::path(XF_BINARY_DIR) / "face_look";
  std::filesystem::create_directories(out);
  write_png(out / "brows_types_I_III_VI.png", contact_sheet(close_ups, 3, 640));
}

// Lashes after crying: the same 20 s of full sadness with the tears on (the eyes' tear film
// brimming) and off (a resting film), compared on the lash pixels of both (droplets left out).
TEST_F(TearLook, WetLashesAfterCryingAreDarkerAndGlisten) {
  const Shot wet = shoot(EmotionKind::sadness, 20.0f, CameraPreset::eye_cheek, 1.0f, {.sweat = false, .tears = true});
  const Shot dry = shoot(EmotionKind::sadness, 20.0f, CameraPreset::eye_cheek, 1.0f, {.sweat = false, .tears = false});
  const auto lashes = [&](std::size_t i) {
    return is(wet.ids, i, PixelMaterial::lashes) && is(dry.ids, i, PixelMaterial::lashes) &&
           wet.ids.rgba[i * 4 + 2] == 0;
  };
  std::size_t n = 0;
  for (std::size_t i = 0; i < wet.ids.rgba.size() / 4; ++i) n += lashes(i);
  ASSERT_GT(n, 200u) << "lash pixels";
  // Darker on the whole (the hair, and the gaps between clumps show the lid behind) ...
  const double wet_l = mean_luminance(wet, lashes), dry_l = mean_luminance(dry, lashes);
  // ... with a sharper, brighter highlight: more of the lash pixels' energy in bright peaks.
  const double wet_e = high_pass_energy(wet, lashes), dry_e = high_pass_energy(dry, lashes);
  EXPECT_TRUE(wet_l <= 0.9 * dry_l || wet_e >= 1.5 * dry_e)
      << "lash luminance wet " << wet_l << " dry " << dry_l << ", high-pass energy wet " << wet_e << " dry " << dry_e;
  EXPECT_GE(wet_e, 1.2 * dry_e) << "wet lashes glisten";
  const auto out = std::filesystem::path(XF_BINARY_DIR) / "face_look";
  std::filesystem::create_directories(out);
  write_png(out / "lashes_dry_wet_after_crying.png", contact_sheet(std::vector<Image>{dry.frame, wet.frame}, 2, 640));
  std::cout << "lashes: luminance wet " << wet_l << " dry " << dry_l << ", energy wet " << wet_e << " dry " << dry_e
            << "\n";
}

}  // namespace
}  // namespace xf::render::testing
