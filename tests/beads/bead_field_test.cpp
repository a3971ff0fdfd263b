// The bead field without a world: secretion, coalescence, hand-over, evaporation, conservation, and
// drops sweeping up the beads they touch.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <xf/beads/bead_field.hpp>

namespace xf::beads {
namespace {

constexpr float particle_volume = 1e-9f;  // 1 mm³

std::vector<glm::vec3> grid_pores(int side, float spacing) {
  std::vector<glm::vec3> pores;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      pores.emplace_back(static_cast<float>(x) * spacing, static_cast<float>(y) * spacing, 0.0f);
  return pores;
}

// A cap at the 70° contact angle: its sphere holds the volume above the skin, its footprint is the
// sphere's radius × sin 70°, its centre lies radius × cos 70° below the skin.
TEST(BeadField, ACapHoldsItsVolumeAtTheContactAngle) {
  const Cap cap = cap_of(particle_volume);
  const double r = cap.sphere_radius, h = r - cap.centre_below_skin;  // the cap's height
  EXPECT_NEAR(3.14159265358979 * h * h * (3.0 * r - h) / 3.0, particle_volume, 1e-6 * particle_volume);
  EXPECT_NEAR(cap.base_radius, r * 0.93969262, 1e-9);
  EXPECT_NEAR(cap.centre_below_skin, r * 0.34202014, 1e-9);
  EXPECT_NEAR(cap_radius(particle_volume), 9.211e-4f, 1e-6f);  // 1 µL: a footprint 1.84 mm across
  EXPECT_EQ(cap_radius(0.0f), 0.0f);
  EXPECT_EQ(cap_radius(-1.0f), 0.0f);
  EXPECT_EQ(cap_radius(std::numeric_limits<float>::quiet_NaN()), 0.0f);
  EXPECT_EQ(cap_of(std::numeric_limits<float>::quiet_NaN()).sphere_radius, 0.0f);
}

TEST(BeadField, GlandsDifferButStayInTheirRange) {
  float lo = 10.0f, hi = 0.0f;
  int fast = 0;
  for (std::uint32_t i = 0; i < 10000; ++i) {
    const float w = gland_weight(i);
    lo = std::min(lo, w), hi = std::max(hi, w);
    fast += w > 2.0f;
  }
  EXPECT_GE(lo, 0.25f);
  EXPECT_LE(hi, 4.75f);
  EXPECT_GT(fast, 200);  // a few in a hundred race ahead
  EXPECT_LT(fast, 1500);
  EXPECT_EQ(gland_weight(7), gland_weight(7));
}

TEST(BeadField, NeighbourPairsAreThePoresWithinReachOnceEach) {
  const auto pores = grid_pores(10, 0.002f);
  const auto pairs = neighbour_pairs(pores, 0.0021f);  // the four grid neighbours only
  EXPECT_EQ(pairs.size(), 2u * 10u * 9u);
  for (const auto& [a, b] : pairs) {
    EXPECT_LT(a, b);
    EXPECT_LT(glm::length(pores[a] - pores[b]), 0.0021f);
  }
  EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
}

TEST(BeadField, BeadsGrowMergeAndHandOverConservingVolume) {
  const auto pores = grid_pores(30, 0.0015f);
  const auto pairs = neighbour_pairs(pores, 0.003f);
  const auto distances = pair_distances(pores, pairs);
  std::vector<float> volumes(pores.size(), 0.0f);
  std::vector<Handover> out;
  double secreted = 0.0, evaporated = 0.0;
  std::size_t merged_away = 0;
  for (int t = 0; t < 1200; ++t) {  // 20 s at 60 Hz, 30 µL/s
    const double dose = 30e-9 / 60.0;
    secreted += dose;
    const StepResult r = step(volumes, pairs, distances, dose, particle_volume, std::exp(-1.0f / 60.0f / 300.0f), out);
    evaporated += r.evaporated;
    merged_away += r.merges;
  }
  const double in_field = total_volume(volumes);
  const double handed = static_cast<double>(out.size()) * particle_volume;
  EXPECT_NEAR(in_field + handed + evaporated, secreted, 1e-5 * secreted);
  EXPECT_GT(out.size(), 20u) << "some beads outgrew a particle";
  EXPECT_GT(merged_away, 20u) << "touching beads coalesced";
  EXPECT_GT(evaporated, 0.0);
  for (float v : volumes) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GE(v, 0.0f);
    EXPECT_LT(v, particle_volume);
  }
}

TEST(BeadField, AFloodIsHandedOverAFewAtATimeAndBadInputIsIgnored) {
  std::vector<float> volumes(4, 0.0f);
  std::vector<Handover> out;
  step(volumes, {}, {}, 1.0, particle_volume, 1.0f, out);  // a litre
  EXPECT_EQ(out.size(), 16u) << "at most four per bead and tick";
  out.clear();
  std::vector<float> bad{std::numeric_limits<float>::quiet_NaN(), -1.0f, std::numeric_limits<float>::infinity(), 0.0f};
  step(bad, {}, {}, std::numeric_limits<double>::quiet_NaN(), particle_volume, 1.0f, out);
  for (float v : bad) EXPECT_EQ(v, 0.0f);
  EXPECT_TRUE(out.empty());
}

// A drop running down a column of beads takes each bead its cap reaches, and only those; a bead
// two drops both reach goes to the first; nothing is lost (the field's loss is what the drops took).
TEST(BeadSweep, ADropTakesTheBeadsItTouchesAndOnlyThose) {
  const auto pores = grid_pores(20, 0.0015f);         // 1.5 mm apart
  std::vector<float> volumes(pores.size(), 0.2e-9f);  // 0.2 µL: caps 0.46 mm
  const double before = total_volume(volumes);
  const float bead_radius = cap_radius(0.2e-9f), drop_radius = 0.78e-3f;
  // Two drops over pore (5, 5); the first also reaches its neighbours 1.5 mm away only if
  // 0.46 + 0.78 mm > 1.5 mm, which it does not: it takes one bead.
  const glm::vec3 at = pores[5 * 20 + 5];
  const std::vector<Drop> drops = {
      {at, drop_radius}, {at, drop_radius}, {pores[12 * 20 + 12] + glm::vec3(0.0f, 0.0f, 0.01f), drop_radius}};
  std::vector<float> taken(drops.size(), -1.0f);
  EXPECT_EQ(sweep(volumes, pores, drops, taken), 1u);
  EXPECT_FLOAT_EQ(taken[0], 0.2e-9f);
  EXPECT_EQ(taken[1], 0.0f) << "the bead went to the first drop that reached it";
  EXPECT_EQ(taken[2], 0.0f) << "a drop 1 cm off the skin's rest surface touches nothing";
  EXPECT_EQ(volumes[5 * 20 + 5], 0.0f);
  EXPECT_GT(volumes[5 * 20 + 6], 0.0f);
  // A bigger drop between four beads reaches all four (each 1.06 mm away).
  const glm::vec3 middle = 0.5f * (pores[7 * 20 + 7] + pores[8 * 20 + 8]);
  const std::vector<Drop> big = {{middle, 1.06e-3f - bead_radius + 1e-5f}};
  std::vector<float> took(1);
  EXPECT_EQ(sweep(volumes, pores, big, took), 4u);
  EXPECT_NEAR(took[0], 4 * 0.2e-9f, 1e-15);
  EXPECT_NEAR(total_volume(volumes) + taken[0] + took[0], before, 1e-6 * before);
}

TEST(BeadSweep, BadDropsAndFarDropsTakeNothing) {
  const auto pores = grid_pores(10, 0.0015f);
  std::vector<float> volumes(pores.size(), 0.5e-9f);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<Drop> drops = {{glm::vec3(nan, 0.0f, 0.0f), 1e-3f},
                                   {pores[3], nan},
                                   {pores[4], -1e-3f},
                                   {glm::vec3(1e30f, -1e30f, 0.0f), 1e-3f},
                                   {glm::vec3(inf), 1e-3f}};
  std::vector<float> taken(drops.size());
  EXPECT_EQ(sweep(volumes, pores, drops, taken), 0u);
  for (float t : taken) EXPECT_EQ(t, 0.0f);
  std::vector<float> too_short(2);
  EXPECT_EQ(sweep(volumes, pores, drops, too_short), 0u) << "`taken` shorter than the drops: nothing done";
  for (float v : volumes) EXPECT_EQ(v, 0.5e-9f);
}

}  // namespace
}  // namespace xf::beads
