// SPH step tests: the grid finds exactly the brute-force neighbours, pairwise forces conserve
// momentum, a still puddle settles near rest density, and 1 and 2 threads agree bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "free_fluid.hpp"
#include "neighbour_list_solver.hpp"
#include "xf/fluid/sph.hpp"
#include "xf/math/hash.hpp"
#include "xf/math/rng.hpp"

namespace {

using namespace xf::fluid;
using namespace xf::fluid::bench;

// The two ways the SPH step is solved: the library's SphSolver (each pair found once) and the
// benchmark support's NeighbourListSolver (what S1 times). with_solver(method, params, f) calls
// f(solver) with a solver of that method and returns what f returns.
enum class SphMethod { neighbour_lists, pairs };
template <class F>
auto with_solver(SphMethod method, const SphParams& params, F&& f) {
  if (method == SphMethod::pairs) {
    SphSolver solver(params);
    return f(solver);
  }
  NeighbourListSolver solver(params);
  return f(solver);
}
const char* name_of(SphMethod method) { return method == SphMethod::pairs ? "pairs" : "lists"; }

ParticleArrays random_cloud(std::size_t n, float extent, std::uint64_t seed) {
  ParticleArrays p;
  xf::Pcg32 rng = xf::Pcg32::seeded(seed);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = rng.uniform(0.0f, extent), y = rng.uniform(0.0f, extent), z = rng.uniform(0.0f, extent);
    p.push(x, y, z);  // drawn in a fixed order (a call's arguments are evaluated in the compiler's)
    p.vx.back() = rng.uniform(-1.0f, 1.0f);
    p.vy.back() = rng.uniform(-1.0f, 1.0f);
    p.vz.back() = rng.uniform(-1.0f, 1.0f);
  }
  return p;
}

SphParams test_params() {
  SphParams params;
  params.support_radius = 0.02f;
  params.particle_mass = mass_for_lattice(1000.0f, 0.01f, 0.02f);
  params.stiffness = 50.0f;
  params.viscosity = 0.2f;
  params.gravity = {0.0f, 0.0f, 0.0f};
  return params;
}

// Density by brute force over all pairs, in double.
std::vector<double> brute_density(const ParticleArrays& p, const SphParams& params, std::uint64_t& pairs) {
  const Kernels k = Kernels::make(params.support_radius);
  std::vector<double> rho(p.size(), 0.0);
  pairs = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size(); ++j) {
      const float dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      rho[i] += params.particle_mass * double(k.poly6_w(r2));
      if (i != j && r2 < k.h2) ++pairs;
    }
  return rho;
}

class GridTest : public ::testing::TestWithParam<float> {};

TEST_P(GridTest, FindsExactlyTheBruteForceNeighbours) {
  // Extent 0.1 m: dense; 5 m: sparse, so many far rows share hash buckets (their candidates
  // fail the distance test). 5,000 particles within 0.1 or 0.4 m get the dense layout.
  for (const std::size_t n : {1500u, 5000u}) {
    ParticleArrays p = random_cloud(n, GetParam(), 7);
    const SphParams params = test_params();
    NeighbourListSolver solver(params);
    solver.compute(p.particles(), p.forces());
    EXPECT_EQ(solver.grid().dense(), n >= NeighbourGrid::min_dense_particles && GetParam() < 1.0f) << n;
    std::uint64_t pairs = 0;
    const auto rho = brute_density(p, params, pairs);
    EXPECT_EQ(solver.last_pair_count(), pairs) << n;
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(p.density[i], rho[i], 1e-4 * rho[i]) << n << ": " << i;
  }
}

// The same through the library's SphSolver, which finds each pair once from the half of the cells ahead
// (NeighbourGrid::forward_ranges): every neighbour pair, none twice, and the densities the pairs'
// terms add up to. Sparse, the 128-bucket table of a few particles wraps around often (the +x
// cell of the last bucket is bucket 0).
TEST_P(GridTest, PairsFindExactlyTheBruteForceNeighbours) {
  for (const std::size_t n : {1500u, 40u, 5000u}) {
    ParticleArrays p = random_cloud(n, GetParam(), 7);
    const SphParams params = test_params();
    SphSolver solver(params);
    solver.compute(p.particles(), p.forces());
    std::uint64_t pairs = 0;
    const auto rho = brute_density(p, params, pairs);
    EXPECT_EQ(solver.last_pair_count(), pairs) << n;
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(p.density[i], rho[i], 1e-4 * rho[i]) << n << ": " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Extents, GridTest, ::testing::Values(0.1f, 0.4f, 5.0f));

// Neighbours exactly at the edge of the sphere and of the cells are found: a lattice whose points
// sit on the cell boundaries with spacings that put neighbours at exactly h and just inside, also
// far from the origin where float rounding of the cell coordinate is coarsest.
TEST(Grid, FindsNeighboursOnCellBoundaries) {
  const SphParams params = test_params();
  const float h = params.support_radius;
  for (const float offset : {0.0f, -3.0f, 250.0f}) {
    for (const float spacing : {h / 2.0f, h / 3.0f, 0.999f * h, h}) {
      ParticleArrays p;
      for (int i = 0; i < 9; ++i)
        for (int j = 0; j < 9; ++j)
          for (int k = 0; k < 9; ++k)
            p.push(offset + static_cast<float>(i) * spacing, offset + static_cast<float>(j) * spacing,
                   offset + static_cast<float>(k) * spacing);
      std::uint64_t pairs = 0;
      brute_density(p, params, pairs);
      for (const SphMethod method : {SphMethod::neighbour_lists, SphMethod::pairs})
        with_solver(method, params, [&](auto& solver) {
          solver.compute(p.particles(), p.forces());
          EXPECT_EQ(solver.last_pair_count(), pairs)
              << "offset " << offset << " spacing " << spacing << " " << name_of(method);
        });
    }
  }
}

// Two particles straddling x = 0 lie in cells (−1, 0, 0) and (0, 0, 0): the last bucket of the
// table and bucket 0, where the +x cell of the one is found across the table's wrap-around. Alone,
// and among far-off lone particles that make the table larger.
TEST(Grid, PairsAreFoundAcrossTheTablesWrapAround) {
  const SphParams params = test_params();
  const float h = params.support_radius;
  for (const int others : {0, 100, 1000}) {
    ParticleArrays p;
    p.push(-0.25f * h, 0.5f * h, 0.5f * h);
    p.push(0.25f * h, 0.5f * h, 0.5f * h);
    for (int e = 0; e < others; ++e) p.push(10.0f + 3.0f * h * static_cast<float>(e), 5.0f, 5.0f);
    SphSolver solver(params);
    solver.compute(p.particles(), p.forces());
    EXPECT_EQ(solver.last_pair_count(), 2u) << others;
    EXPECT_GT(p.density[0], p.density[2 % p.size()] * (others > 0 ? 1.0f : 0.0f)) << others;
  }
}

TEST(Grid, SortedOrderIsAPermutationGroupedByCell) {
  ParticleArrays p = random_cloud(3000, 0.3f, 11);
  NeighbourGrid grid;
  grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 0.02f);
  std::vector<std::uint32_t> order = grid.order();
  std::sort(order.begin(), order.end());
  for (std::uint32_t i = 0; i < order.size(); ++i) ASSERT_EQ(order[i], i);
  // Every particle's own cell is inside one of its neighbour ranges.
  std::array<IndexRange, NeighbourGrid::max_ranges> ranges{};
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const std::uint32_t i = grid.order()[k];
    const auto c = grid.cell_of(p.x[i], p.y[i], p.z[i]);
    const std::size_t n = grid.neighbour_ranges(c[0], c[1], c[2], ranges);
    bool found = false;
    for (std::size_t r = 0; r < n; ++r) found |= (k >= ranges[r].begin && k < ranges[r].end);
    ASSERT_TRUE(found);
    for (std::size_t r = 0; r < n; ++r)  // pairwise disjoint: no candidate is visited twice
      for (std::size_t q = r + 1; q < n; ++q)
        ASSERT_TRUE(ranges[r].end <= ranges[q].begin || ranges[q].end <= ranges[r].begin);
  }
}

// On a grid small enough (the fewest buckets) that far rows often share buckets, every cell's
// ranges hold every particle of its 27 cells and are pairwise disjoint (no candidate twice), and
// the count of their slots is what neighbour_ranges reports.
TEST(Grid, RangesOfASmallTableHoldTheTwentySevenCellsOnce) {
  ParticleArrays p = random_cloud(40, 0.3f, 5);  // 128 buckets for cells across 15 cells a side
  NeighbourGrid grid;
  grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 0.02f);
  ASSERT_EQ(grid.bucket_count(), NeighbourGrid::min_buckets);
  std::array<IndexRange, NeighbourGrid::max_ranges> ranges{};
  std::size_t far_candidates = 0;
  for (std::int32_t cz = -1; cz <= 16; ++cz)
    for (std::int32_t cy = -1; cy <= 16; ++cy)
      for (std::int32_t cx = -1; cx <= 16; ++cx) {
        std::uint32_t candidates = 0;
        const std::size_t n = grid.neighbour_ranges(cx, cy, cz, ranges, &candidates);
        std::vector<int> seen(grid.size(), 0);
        std::uint32_t slots = 0;
        for (std::size_t r = 0; r < n; ++r)
          for (std::uint32_t k = ranges[r].begin; k < ranges[r].end; ++k, ++slots) ++seen[k];
        ASSERT_EQ(candidates, slots);
        for (std::size_t k = 0; k < grid.size(); ++k) {
          ASSERT_LE(seen[k], 1) << "slot " << k << " twice for cell " << cx << "," << cy << "," << cz;
          const std::uint32_t i = grid.order()[k];
          const auto c = grid.cell_of(p.x[i], p.y[i], p.z[i]);
          const bool near = std::abs(c[0] - cx) <= 1 && std::abs(c[1] - cy) <= 1 && std::abs(c[2] - cz) <= 1;
          if (near) {
            ASSERT_EQ(seen[k], 1) << "slot " << k << " missing for cell " << cx << "," << cy << "," << cz;
          }
          far_candidates += static_cast<std::size_t>(!near && seen[k] == 1);
        }
      }
  EXPECT_GT(far_candidates, 0u);  // far rows did share buckets: the test saw the hash collide
}

// The dense layout is taken where the box of the particles' cells, padded by one cell, has no more
// cells than the table has buckets, and only from min_dense_particles particles on; one particle
// far off, or a layout not allowed, keeps the hash.
TEST(Grid, CompactParticlesAreLaidOutDenselyAndSpreadOnesHashed) {
  const std::size_t n = NeighbourGrid::min_dense_particles;
  ParticleArrays p = random_cloud(n, 0.3f, 4);  // 14 + 3 cells a side: 4,913 of 8,192 buckets
  NeighbourGrid grid;
  grid.build(p.x.data(), p.y.data(), p.z.data(), n, 0.02f);
  EXPECT_TRUE(grid.dense());
  grid.build(p.x.data(), p.y.data(), p.z.data(), n - 1, 0.02f);
  EXPECT_FALSE(grid.dense()) << "below min_dense_particles";
  grid.allow_dense_layout(false);
  grid.build(p.x.data(), p.y.data(), p.z.data(), n, 0.02f);
  EXPECT_FALSE(grid.dense()) << "not allowed";
  grid.allow_dense_layout(true);
  p.x[n / 2] = 1.0f;  // 50 + 3 cells along x: 15,317 cells
  grid.build(p.x.data(), p.y.data(), p.z.data(), n, 0.02f);
  EXPECT_FALSE(grid.dense()) << "one particle 1 m off";
  p.x[n / 2] = -1.0e9f;  // clamped far away
  grid.build(p.x.data(), p.y.data(), p.z.data(), n, 0.02f);
  EXPECT_FALSE(grid.dense()) << "one particle far off";
}

// In the dense layout no two cells of the padded box share a bucket: every occupied cell's ranges
// hold exactly the particles of its 27 cells, once each and nothing else, and in the order the
// hash gives them (row by row, each row's three cells in x order, input order within a cell).
TEST(Grid, DenseRangesHoldTheTwentySevenCellsOnceInTheHashsOrder) {
  ParticleArrays p = random_cloud(5000, 0.2f, 8);
  NeighbourGrid dense, hashed;
  dense.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 0.02f);
  hashed.allow_dense_layout(false);
  hashed.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 0.02f);
  ASSERT_TRUE(dense.dense());
  ASSERT_FALSE(hashed.dense());
  EXPECT_NE(dense.order(), hashed.order());  // the layouts do differ
  std::array<IndexRange, NeighbourGrid::max_ranges> ranges{};
  const auto candidates_of = [&](const NeighbourGrid& grid, std::array<std::int32_t, 3> c, bool near_only) {
    std::vector<std::uint32_t> found;  // input indices, in candidate order
    const std::size_t n = grid.neighbour_ranges(c[0], c[1], c[2], ranges);
    for (std::size_t r = 0; r < n; ++r)
      for (std::uint32_t k = ranges[r].begin; k < ranges[r].end; ++k) {
        const std::uint32_t i = grid.order()[k];
        const auto ci = grid.cell_of(p.x[i], p.y[i], p.z[i]);
        const bool near = std::abs(ci[0] - c[0]) <= 1 && std::abs(ci[1] - c[1]) <= 1 && std::abs(ci[2] - c[2]) <= 1;
        EXPECT_TRUE(near || !near_only) << "particle " << i << " is no candidate of its cell";
        if (near) found.push_back(i);
      }
    return found;
  };
  for (std::size_t i = 0; i < p.size(); i += 7) {
    const auto c = dense.cell_of(p.x[i], p.y[i], p.z[i]);
    const std::vector<std::uint32_t> from_dense = candidates_of(dense, c, true);
    std::vector<std::uint32_t> expected;
    for (std::uint32_t j = 0; j < p.size(); ++j) {
      const auto cj = dense.cell_of(p.x[j], p.y[j], p.z[j]);
      if (std::abs(cj[0] - c[0]) <= 1 && std::abs(cj[1] - c[1]) <= 1 && std::abs(cj[2] - c[2]) <= 1)
        expected.push_back(j);
    }
    ASSERT_EQ(from_dense.size(), expected.size()) << i;
    ASSERT_EQ(from_dense, candidates_of(hashed, c, false)) << i;
  }
}

// The counting sort on the threads (one slice of the input per thread, each counted into a window
// of its own) gives the serial sort's order, ranks and bucket starts, for input in no order, in
// sorted order (each slice its own stretch of buckets), reversed, and all in one cell, in either
// layout, on 2 to 4 threads.
TEST(Grid, SortingOnTheThreadsGivesTheSerialSort) {
  const std::size_t n = 9000;
  ParticleArrays cloud = random_cloud(n, 0.3f, 21);
  ParticleArrays sorted, reversed, piled;
  NeighbourGrid first;
  first.build(cloud.x.data(), cloud.y.data(), cloud.z.data(), n, 0.02f);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = first.order()[k];
    sorted.push(cloud.x[i], cloud.y[i], cloud.z[i]);
    reversed.push(cloud.x[n - 1 - k], cloud.y[n - 1 - k], cloud.z[n - 1 - k]);
    piled.push(0.005f + 1e-6f * static_cast<float>(k % 7), 0.005f, 0.005f);
  }
  for (const ParticleArrays* p : {&cloud, &sorted, &reversed, &piled})
    for (const bool dense : {true, false}) {
      NeighbourGrid serial;
      serial.allow_dense_layout(dense);
      serial.build(p->x.data(), p->y.data(), p->z.data(), n, 0.02f);
      for (const unsigned threads : {2u, 3u, 4u}) {
        SCOPED_TRACE(::testing::Message() << (p == &cloud      ? "in no order"
                                              : p == &sorted   ? "sorted"
                                              : p == &reversed ? "reversed"
                                                               : "piled")
                                          << (dense ? ", dense" : ", hashed") << ", " << threads << " threads");
        WorkerPool pool(threads);
        NeighbourGrid grid;
        grid.allow_dense_layout(dense);
        grid.build(p->x.data(), p->y.data(), p->z.data(), n, 0.02f, &pool);
        ASSERT_EQ(grid.dense(), serial.dense());
        ASSERT_EQ(grid.order(), serial.order());
        ASSERT_EQ(grid.rank(), serial.rank());
        for (std::uint32_t b = 0; b <= grid.bucket_count(); b += 1 + b % 5)  // the buckets' starts
          ASSERT_EQ(grid.bucket_end(b > 0 ? b - 1 : 0), serial.bucket_end(b > 0 ? b - 1 : 0)) << b;
      }
    }
  // The same points read where they are: interleaved (x, y, z) records, and through an index (the
  // layouts a face's Particle components are read in), on the threads.
  std::vector<float> records(3 * n);
  std::vector<std::uint32_t> index(n);
  for (std::size_t i = 0; i < n; ++i) {
    index[i] = static_cast<std::uint32_t>(n - 1 - i);  // point i is record n − 1 − i
    records[3 * index[i]] = sorted.x[i];
    records[3 * index[i] + 1] = sorted.y[i];
    records[3 * index[i] + 2] = sorted.z[i];
  }
  NeighbourGrid packed;
  packed.build(sorted.x.data(), sorted.y.data(), sorted.z.data(), n, 0.02f);
  WorkerPool pool(2);
  NeighbourGrid strided;
  strided.build(PointArrays{records.data(), records.data() + 1, records.data() + 2, 3 * sizeof(float), index.data()}, n,
                0.02f, &pool);
  EXPECT_TRUE(strided.dense());
  EXPECT_EQ(strided.order(), packed.order());
  EXPECT_EQ(strided.rank(), packed.rank());
}

// The dense layout's box is found by a compiled copy of the hot loops (eight lanes at a time, the
// rest one by one): every copy sorts the particles as the grid does one point at a time.
TEST(Grid, TheDenseLayoutIsTheSameInEveryCopy) {
  ParticleArrays p = random_cloud(4099, 0.25f, 12);  // not a multiple of 8: the tails run too
  p.x[4098] = -0.05f;                                // the lowest x last, the highest y first
  p.y[0] = 0.3f;
  NeighbourGrid scalar;
  scalar.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 0.02f);  // no bounds kernel
  ASSERT_TRUE(scalar.dense());
  for (const SimdLevel level : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
    SphSolver solver(test_params());
    solver.set_simd(level);
    solver.compute(p.particles(), p.forces());
    SCOPED_TRACE(solver.simd_name());
    ASSERT_TRUE(solver.grid().dense());
    ASSERT_EQ(solver.grid().order(), scalar.order());
  }
}

// The grid's smallest table is the smallest in which the row hash keeps the nine rows around a
// cell apart (every larger one up to 2^31 is checked by a static_assert in neighbour_grid.hpp):
// one half its size would need the overlap test per cell.
TEST(Grid, TheSmallestTableIsTheSmallestWhoseNineRowsLieApart) {
  EXPECT_TRUE(NeighbourGrid::rows_lie_apart(NeighbourGrid::min_buckets));
  EXPECT_FALSE(NeighbourGrid::rows_lie_apart(NeighbourGrid::min_buckets / 2));
  NeighbourGrid grid;
  const float one[] = {0.0f};
  grid.build(one, one, one, 1, 0.02f);
  EXPECT_EQ(grid.bucket_count(), NeighbourGrid::min_buckets);
}

// The SIMD copies work out cells 8 or 16 at a time (floor, clamp): at cell edges, below zero and
// far away (clamped) they must sort the particles exactly as cell_of() does one at a time.
TEST(Grid, CellsAreTheSameInEveryCopyAtCellEdgesAndFarAway) {
  const float h = 0.02f;
  const float edges[] = {-0.04f, -0.02f, -0.0200001f, -1e-9f, 0.0f,    1e-9f,   0.02f,    0.0399999f,
                         0.04f,  0.5f,   -0.5f,       3.0e9f, -3.0e9f, 1.0e38f, -1.0e38f, 0.06f};
  ParticleArrays p;
  xf::Pcg32 rng = xf::Pcg32::seeded(9);
  for (int i = 0; i < 203; ++i) {  // not a multiple of 8 or 16: the scalar tails run too
    const auto pick = [&] { return edges[rng.next_u32() % (sizeof edges / sizeof edges[0])]; };
    p.push(pick(), pick(), pick());
  }
  NeighbourGrid scalar;
  scalar.build(p.x.data(), p.y.data(), p.z.data(), p.size(), h);  // cell_of(), one at a time
  for (const SimdLevel level : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
    SphSolver solver(test_params());
    solver.set_simd(level);
    solver.compute(p.particles(), p.forces());
    SCOPED_TRACE(solver.simd_name());
    ASSERT_EQ(solver.grid().order(), scalar.order());
    ASSERT_EQ(solver.grid().rank(), scalar.rank());
  }
}

void expect_momentum_conserved(const SphParams& params, SphMethod method) {
  SCOPED_TRACE(name_of(method));
  ParticleArrays p = random_cloud(2000, 0.12f, 3);
  with_solver(method, params, [&](auto& solver) { solver.compute(p.particles(), p.forces()); });
  double sum[3] = {0, 0, 0}, mag = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sum[0] += double(p.ax[i]);
    sum[1] += double(p.ay[i]);
    sum[2] += double(p.az[i]);
    mag += std::sqrt(double(p.ax[i]) * p.ax[i] + double(p.ay[i]) * p.ay[i] + double(p.az[i]) * p.az[i]);
  }
  ASSERT_GT(mag, 0.0);
  for (double s : sum) EXPECT_LT(std::abs(s), 1e-5 * mag);
}

// Each force on its own (pressure of both signs, viscosity, cohesion), by both solvers.
TEST(Sph, PressureViscosityAndCohesionForcesEachConserveMomentum) {
  struct Force {
    float stiffness, viscosity, cohesion;
  };
  const SphParams base = test_params();
  for (const Force f :
       {Force{base.stiffness, 0.0f, base.cohesion}, Force{0.0f, 1.0f, base.cohesion}, Force{0.0f, 0.0f, 5.0f}}) {
    SphParams params = test_params();
    params.stiffness = f.stiffness;
    params.viscosity = f.viscosity;
    params.cohesion = f.cohesion;
    params.clamp_negative_pressure = false;  // both signs of pressure
    for (const SphMethod method : {SphMethod::neighbour_lists, SphMethod::pairs})
      expect_momentum_conserved(params, method);
  }
}

TEST(Sph, LatticeMassGivesRestDensityInTheBulk) {
  ParticleArrays p;
  add_block(p, {0, 0, 0}, {0.2f, 0.2f, 0.2f}, 0.01f);
  for (const SphMethod method : {SphMethod::neighbour_lists, SphMethod::pairs}) {
    SCOPED_TRACE(name_of(method));
    with_solver(method, test_params(), [&](auto& solver) { solver.compute(p.particles(), p.forces()); });
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool interior =
          p.x[i] > 0.03f && p.x[i] < 0.17f && p.y[i] > 0.03f && p.y[i] < 0.17f && p.z[i] > 0.03f && p.z[i] < 0.17f;
      if (interior) {
        EXPECT_NEAR(p.density[i], 1000.0f, 0.5f);
      }
    }
  }
}

TEST(Sph, NegativePressureIsClamped) {
  ParticleArrays p = random_cloud(200, 0.5f, 5);  // sparse: density far below ρ0
  for (const SphMethod method : {SphMethod::neighbour_lists, SphMethod::pairs}) {
    with_solver(method, test_params(), [&](auto& solver) { solver.compute(p.particles(), p.forces()); });
    for (float v : p.pressure) EXPECT_EQ(v, 0.0f) << name_of(method);
  }
}

TEST(Sph, StillPuddleSettlesNearRestDensity) {
  // 12×6×12 particles (spacing 1 cm) in a 12×20×12 cm box under gravity, 2 s of simulated time.
  SphParams params = test_params();
  params.gravity = {0.0f, -9.81f, 0.0f};
  const float depth = 0.06f;
  params.stiffness = 200.0f * 9.81f * depth;  // c = 10 sqrt(2 g H): hydrostatic compression ~0.5 %
  params.viscosity = 5.0f;                    // strongly damped: the test is about the settled state, not the sloshing
  ParticleArrays p;
  add_block(p, {0, 0, 0}, {0.12f, depth, 0.12f}, 0.01f);
  const Box box{{0, 0, 0}, {0.12f, 0.2f, 0.12f}, 0.0f};
  NeighbourListSolver solver(params);
  const float dt = stable_substep(params, 0.5f);
  const int steps = static_cast<int>(2.0f / dt);
  for (int s = 0; s < steps; ++s) {
    solver.compute(p.particles(), p.forces());
    integrate_in_box(dt, box, p.size(), p.ax.data(), p.ay.data(), p.az.data(), p.x.data(), p.y.data(), p.z.data(),
                     p.vx.data(), p.vy.data(), p.vz.data());
  }
  solver.compute(p.particles(), p.forces());
  // Particles at least h away from the free surface and the side walls: the bulk of the puddle.
  float top = 0.0f;
  for (float y : p.y) top = std::max(top, y);
  double sum = 0.0, max_speed = 0.0, speed_sum = 0.0;
  int count = 0;
  float lo = 1e9f, hi = 0.0f;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double speed = std::sqrt(double(p.vx[i]) * p.vx[i] + double(p.vy[i]) * p.vy[i] + double(p.vz[i]) * p.vz[i]);
    max_speed = std::max(max_speed, speed);
    speed_sum += speed;
    const bool bulk = p.y[i] < top - 0.02f && p.x[i] > 0.02f && p.x[i] < 0.10f && p.z[i] > 0.02f && p.z[i] < 0.10f;
    if (!bulk) continue;
    sum += p.density[i];
    lo = std::min(lo, p.density[i]);
    hi = std::max(hi, p.density[i]);
    ++count;
  }
  ASSERT_GT(count, 50);
  const double mean = sum / count;
  // Stated band: bulk density within 0.99–1.02 ρ0 (mean) and every bulk particle within ±3 %.
  EXPECT_GT(mean, 990.0);
  EXPECT_LT(mean, 1020.0);
  EXPECT_GT(lo, 970.0f);
  EXPECT_LT(hi, 1030.0f);
  // Settled: the bulk at rest, a few surface particles still jiggling (their exact speeds are
  // sensitive to round-off, so only bounded loosely).
  EXPECT_LT(speed_sum / static_cast<double>(p.size()), 0.01);
  EXPECT_LT(max_speed, 0.25);
}

std::uint64_t hash_arrays(const ParticleArrays& p) {
  xf::Hasher64 h;
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.density})
    h.bytes(v->data(), v->size() * sizeof(float));
  return h.finish();
}

// The scene of the determinism tests: a small dam break with cohesion, `steps` steps; returns the
// hash of the particle state and the name of the copy of the hot loops that ran. `from_solver`:
// integrated from the accelerations where the solver keeps them (what S1 times), instead of from
// output arrays.
std::uint64_t small_dam_break(int steps, SimdLevel level, unsigned threads, std::string& simd_name,
                              bool from_solver = false, SphMethod method = SphMethod::neighbour_lists) {
  SphParams params = test_params();
  params.gravity = {0.0f, -9.81f, 0.0f};
  params.cohesion = 1.0f;
  ParticleArrays p;
  add_block(p, {0, 0, 0}, {0.1f, 0.2f, 0.1f}, 0.01f);
  const Box box{{0, 0, 0}, {0.4f, 0.4f, 0.1f}, 0.3f};
  WorkerPool pool(threads);
  with_solver(method, params, [&](auto& solver) {
    solver.set_simd(level);
    simd_name = solver.simd_name();
    for (int s = 0; s < steps; ++s) {
      if (from_solver) {
        solver.compute(p.particles(), SphForces{}, &pool);
        integrate_in_box(5e-4f, box, solver, p.size(), p.x.data(), p.y.data(), p.z.data(), p.vx.data(), p.vy.data(),
                         p.vz.data(), &pool);
        for (std::size_t i = 0; i < p.size(); ++i) p.density[i] = solver.result(i).density;
        continue;
      }
      solver.compute(p.particles(), p.forces(), &pool);
      integrate_in_box(5e-4f, box, p.size(), p.ax.data(), p.ay.data(), p.az.data(), p.x.data(), p.y.data(), p.z.data(),
                       p.vx.data(), p.vy.data(), p.vz.data(), &pool);
    }
  });
  return hash_arrays(p);
}

// A small dam break `steps` steps in (neighbour lists), with one particle far off alone (gravity
// only): dense bulk, splashing surface and a lone drop in one state.
ParticleArrays dam_break_partway(const SphParams& params, int steps) {
  ParticleArrays p;
  add_block(p, {0, 0, 0}, {0.1f, 0.2f, 0.1f}, 0.01f);
  p.push(0.3f, 0.3f, 0.05f);
  const Box box{{0, 0, 0}, {0.4f, 0.4f, 0.1f}, 0.3f};
  NeighbourListSolver solver(params);
  for (int s = 0; s < steps; ++s) {
    solver.compute(p.particles(), p.forces());
    integrate_in_box(5e-4f, box, p.size(), p.ax.data(), p.ay.data(), p.az.data(), p.x.data(), p.y.data(), p.z.data(),
                     p.vx.data(), p.vy.data(), p.vz.data());
  }
  return p;
}

// Without output arrays compute() leaves its results in place: result(i) reads exactly what it
// writes into SphForces otherwise (a dam break partway, with lone particles and dense ones).
TEST(Sph, ResultReadsWhatComputeWritesOut) {
  SphParams params = test_params();
  params.gravity = {0.0f, -9.81f, 0.0f};
  params.cohesion = 1.0f;
  ParticleArrays p = dam_break_partway(params, 20);
  for (const SphMethod method : {SphMethod::neighbour_lists, SphMethod::pairs}) {
    SCOPED_TRACE(name_of(method));
    with_solver(method, params, [&](auto& solver) { solver.compute(p.particles(), p.forces()); });
    with_solver(method, params, [&](auto& in_place) {
      in_place.compute(p.particles(), SphForces{});
      for (std::size_t i = 0; i < p.size(); ++i) {
        const SphResult r = in_place.result(i);
        ASSERT_EQ(r.ax, p.ax[i]) << i;
        ASSERT_EQ(r.ay, p.ay[i]) << i;
        ASSERT_EQ(r.az, p.az[i]) << i;
        ASSERT_EQ(r.density, p.density[i]) << i;
      }
    });
    EXPECT_EQ(p.ay.back(), params.gravity[1]);
  }
}

// The baseline, AVX2 and AVX-512 copies of the hot loops give the same bits, so a replay does not
// depend on the CPU it runs on. A copy this CPU lacks falls back to a narrower one, which then has
// nothing to compare against: it is reported, and the test fails only if even AVX2 cannot run where
// the CPU has it.
TEST(Sph, SimdLevelsAreBitIdentical) {
  std::string baseline_name;
  const std::uint64_t baseline = small_dam_break(40, SimdLevel::baseline, 1, baseline_name);
  EXPECT_EQ(baseline_name, "baseline");
  int compared = 0;
  for (const SimdLevel level : {SimdLevel::avx2, SimdLevel::avx512}) {
    std::string name;
    const std::uint64_t hash = small_dam_break(40, level, 1, name);
    EXPECT_EQ(baseline, hash) << baseline_name << " vs " << name;
    compared += name != baseline_name ? 1 : 0;
  }
  if (compared == 0) GTEST_SKIP() << "this CPU has neither AVX2 nor AVX-512: only the baseline copy runs";
}

// Drops of one to six particles, far apart (a face's sweat): most lists are short, which the
// AVX-512 copy sums four particles at a time (force_sums_quad) and the others one or two at a
// time. Every copy gives every particle the same bits, with cohesion on and off.
TEST(Sph, SimdLevelsAreBitIdenticalForSmallDrops) {
  ParticleArrays p;
  xf::Pcg32 rng = xf::Pcg32::seeded(21);
  const float h = test_params().support_radius;
  std::size_t short_lists = 0;  // particles of drops of two to four: one to three neighbours
  for (int d = 0; d < 400; ++d) {
    const float cx = static_cast<float>(d % 20) * 5.0f * h, cy = static_cast<float>(d / 20) * 5.0f * h;
    const int size = 1 + static_cast<int>(rng.next_u32() % 6);
    short_lists += size >= 2 && size <= 4 ? static_cast<std::size_t>(size) : 0u;
    for (int q = 0; q < size; ++q) {
      const float dx = rng.uniform(-0.3f, 0.3f), dy = rng.uniform(-0.3f, 0.3f), dz = rng.uniform(-0.3f, 0.3f);
      p.push(cx + dx * h, cy + dy * h, dz * h);
      p.vx.back() = rng.uniform(-0.1f, 0.1f);
      p.vy.back() = rng.uniform(-0.1f, 0.1f);
      p.vz.back() = rng.uniform(-0.1f, 0.1f);
    }
  }
  ASSERT_GT(short_lists, 200u);
  bool compared_avx512 = false;
  for (const float cohesion : {0.0f, 2.0f}) {
    SphParams params = test_params();
    params.cohesion = cohesion;
    params.rest_density = 50.0f;  // below a small drop's density: its pressure pushes too
    for (const SphMethod method : {SphMethod::neighbour_lists, SphMethod::pairs}) {
      ParticleArrays reference = p;
      with_solver(method, params, [&](auto& baseline) {
        baseline.set_simd(SimdLevel::baseline);
        baseline.compute(reference.particles(), reference.forces());
      });
      for (const SimdLevel level : {SimdLevel::avx2, SimdLevel::avx512}) {
        ParticleArrays out = p;
        with_solver(method, params, [&](auto& solver) {
          solver.set_simd(level);
          solver.compute(out.particles(), out.forces());
          SCOPED_TRACE(std::string(solver.simd_name()) + (cohesion != 0.0f ? " with cohesion" : "") + ", " +
                       name_of(method));
          compared_avx512 = compared_avx512 || std::string(solver.simd_name()) == "avx512";
          for (const auto field :
               {&ParticleArrays::ax, &ParticleArrays::ay, &ParticleArrays::az, &ParticleArrays::density})
            ASSERT_EQ(std::memcmp((out.*field).data(), (reference.*field).data(), p.size() * sizeof(float)), 0);
        });
      }
    }
  }
  if (!compared_avx512) GTEST_SKIP() << "this CPU has no AVX-512: the four-particle sums did not run";
}

// Each copy names itself, and a level the CPU lacks falls back to a narrower copy, never a wider.
TEST(Sph, SimdLevelNamesTheCopyThatRuns) {
  SphSolver solver;
  solver.set_simd(SimdLevel::baseline);
  EXPECT_STREQ(solver.simd_name(), "baseline");
  solver.set_simd(SimdLevel::avx2);
  const std::string avx2 = solver.simd_name();
  EXPECT_TRUE(avx2 == "avx2" || avx2 == "baseline") << avx2;
  solver.set_simd(SimdLevel::avx512);
  const std::string avx512 = solver.simd_name();
  EXPECT_TRUE(avx512 == "avx512" || avx512 == avx2) << avx512;
  solver.set_simd(SimdLevel::best);
  EXPECT_EQ(std::string(solver.simd_name()), avx512);
}

// The golden state: the small dam break after 60 steps hashes to a fixed value on every machine,
// with either copy of the hot loops and any thread count. A change to the SPH numerics changes it
// on purpose; update it then, and say so in the commit.
TEST(Sph, SmallDamBreakMatchesTheGoldenHash) {
  constexpr std::uint64_t golden = 0xd623c53624fe90caULL;
  for (const SimdLevel level : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
    std::string name;
    const std::uint64_t actual = small_dam_break(60, level, 2, name);
    EXPECT_EQ(actual, golden) << std::hex << name << ": actual 0x" << actual;
  }
  // Integrating from where the solver keeps the accelerations (as S1 does) gives the same bits.
  std::string name;
  const std::uint64_t from_solver = small_dam_break(60, SimdLevel::best, 2, name, true);
  EXPECT_EQ(from_solver, golden) << std::hex << name << " from the solver: actual 0x" << from_solver;
}

// The layout changes where the particles sit in the sorted arrays, not which neighbours a particle
// has or the order of its force sums: on a cloud where the hash's rows collide (more candidates
// than the dense layout examines), both find the same pairs, and every density and acceleration
// agrees to float rounding (a density sums its terms lane by lane, and a collision moves the later
// terms to other lanes). Each layout gives the same bits on one thread and on two, step after step.
TEST(Sph, DenseAndHashedGridsFindTheSameNeighboursAndAgreeToRounding) {
  SphParams params = test_params();
  params.cohesion = 1.0f;
  params.clamp_negative_pressure = false;
  const ParticleArrays cloud = random_cloud(5000, 0.4f, 17);
  ParticleArrays dense = cloud, hashed = cloud;
  NeighbourListSolver with_dense(params), with_hash(params);
  with_hash.allow_dense_grid(false);
  with_dense.compute(dense.particles(), dense.forces());
  with_hash.compute(hashed.particles(), hashed.forces());
  ASSERT_TRUE(with_dense.grid().dense());
  ASSERT_FALSE(with_hash.grid().dense());
  EXPECT_GT(with_hash.last_candidate_count(), with_dense.last_candidate_count());  // the hash collided
  EXPECT_EQ(with_dense.last_pair_count(), with_hash.last_pair_count());
  double scale = 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i) scale = std::max(scale, std::abs(double(hashed.ax[i])));
  ASSERT_GT(scale, 0.0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_NEAR(dense.density[i], hashed.density[i], 1e-6f * hashed.density[i]) << i;
    for (const auto a : {&ParticleArrays::ax, &ParticleArrays::ay, &ParticleArrays::az})
      EXPECT_NEAR((dense.*a)[i], (hashed.*a)[i], 1e-4 * scale) << i;
  }

  SphParams falling = test_params();
  falling.gravity = {0.0f, -9.81f, 0.0f};
  falling.cohesion = 1.0f;
  const auto run = [&](bool dense_grid, unsigned threads) {
    ParticleArrays p;
    add_block(p, {0, 0, 0}, {0.15f, 0.2f, 0.18f}, 0.01f);  // 5,400 particles
    const Box box{{0, 0, 0}, {0.5f, 0.4f, 0.18f}, 0.3f};
    NeighbourListSolver solver(falling);
    solver.allow_dense_grid(dense_grid);
    WorkerPool pool(threads);
    for (int s = 0; s < 30; ++s) {
      solver.compute(p.particles(), p.forces(), &pool);
      EXPECT_EQ(solver.grid().dense(), dense_grid) << s;
      integrate_in_box(5e-4f, box, p.size(), p.ax.data(), p.ay.data(), p.az.data(), p.x.data(), p.y.data(), p.z.data(),
                       p.vx.data(), p.vy.data(), p.vz.data(), &pool);
    }
    return hash_arrays(p);
  };
  EXPECT_EQ(run(true, 2), run(true, 1));
  EXPECT_EQ(run(false, 2), run(false, 1));
}

// A free fluid kept in the solver's sorted order (integrate_in_box_sorted, what S1 times): each
// particle moves exactly as integrate_in_box moves it (from output arrays or from the solver, in
// every compiled copy), and lands in its sorted slot with its results; over many steps any thread
// count gives the same bits; a solver that took another number of particles is a clear error that
// moves nothing.
TEST(Sph, IntegratingInSortedOrderMovesEachParticleAsInItsOwnOrder) {
  SphParams params = test_params();
  params.gravity = {0.0f, -9.81f, 0.0f};
  params.cohesion = 1.0f;
  const Box box{{0, 0, 0}, {0.5f, 0.4f, 0.18f}, 0.3f};
  ParticleArrays start;
  add_block(start, {0, 0, 0}, {0.15f, 0.2f, 0.18f}, 0.01f);
  start.x[7] = 0.15f;  // moving out through the walls at x = 0 and z = 0.18: they bounce
  start.vx[7] = -400.0f;
  start.z[8] = 0.17f;
  start.vz[8] = 5.0f;
  start.push(0.45f, 0.35f, 0.1f);  // alone (no neighbour sees its velocity), falling infinitely
  start.vy.back() = -std::numeric_limits<float>::infinity();  // fast: its velocity becomes 0
  const auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v); };
  NeighbourListSolver solver(params);
  ParticleArrays spare, from_arrays = start;  // moved from output arrays: the widest copy
  solver.compute(start.particles(), from_arrays.forces());
  integrate_in_box(5e-3f, box, from_arrays.size(), from_arrays.ax.data(), from_arrays.ay.data(), from_arrays.az.data(),
                   from_arrays.x.data(), from_arrays.y.data(), from_arrays.z.data(), from_arrays.vx.data(),
                   from_arrays.vy.data(), from_arrays.vz.data());
  for (const SimdLevel level : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
    solver.set_simd(level);
    SCOPED_TRACE(solver.simd_name());
    ParticleArrays own = start, sorted = start;
    solver.compute(start.particles(), SphForces{});
    integrate_in_box(5e-3f, box, solver, own.size(), own.x.data(), own.y.data(), own.z.data(), own.vx.data(),
                     own.vy.data(), own.vz.data());
    integrate_in_box_sorted(5e-3f, box, solver, sorted, spare);
    ASSERT_EQ(sorted.size(), own.size());
    for (const auto a : {&ParticleArrays::x, &ParticleArrays::y, &ParticleArrays::z, &ParticleArrays::vx,
                         &ParticleArrays::vy, &ParticleArrays::vz})
      ASSERT_EQ(std::memcmp((own.*a).data(), (from_arrays.*a).data(), own.size() * sizeof(float)),
                0);  // every copy alike
    EXPECT_EQ(own.vy.back(), 0.0f);
    EXPECT_EQ(own.y.back(), 0.0f);
    EXPECT_EQ(own.x[7], 0.0f);
    EXPECT_GT(own.vx[7], 0.0f);
    EXPECT_EQ(own.z[8], 0.18f);
    EXPECT_LT(own.vz[8], 0.0f);
    for (std::size_t k = 0; k < sorted.size(); ++k) {
      const std::uint32_t i = solver.grid().order()[k];
      const SphResult r = solver.result(i);
      for (const auto a : {&ParticleArrays::x, &ParticleArrays::y, &ParticleArrays::z, &ParticleArrays::vx,
                           &ParticleArrays::vy, &ParticleArrays::vz})
        ASSERT_EQ(bits((sorted.*a)[k]), bits((own.*a)[i])) << k;
      ASSERT_EQ(bits(sorted.ax[k]), bits(r.ax)) << k;
      ASSERT_EQ(bits(sorted.ay[k]), bits(r.ay)) << k;
      ASSERT_EQ(bits(sorted.az[k]), bits(r.az)) << k;
      ASSERT_EQ(bits(sorted.density[k]), bits(r.density)) << k;
    }
  }

  const auto run = [&](unsigned threads) {
    ParticleArrays p = start, other;
    NeighbourListSolver s(params);
    WorkerPool pool(threads);
    for (int step = 0; step < 40; ++step) {
      s.compute(p.particles(), SphForces{}, &pool);
      integrate_in_box_sorted(5e-4f, box, s, p, other, &pool);
    }
    return hash_arrays(p);
  };
  const std::uint64_t one = run(1);
  EXPECT_EQ(run(2), one);
  EXPECT_EQ(run(3), one);

  ParticleArrays fewer = start;
  fewer.resize(start.size() - 1);
  const ParticleArrays before = fewer;
  EXPECT_THROW(integrate_in_box_sorted(5e-4f, box, solver, fewer, spare), std::invalid_argument);
  EXPECT_EQ(fewer.x, before.x);
  EXPECT_EQ(fewer.vx, before.vx);
}

TEST(Sph, TwoThreadsAreBitIdenticalToOne) {
  std::string name;
  EXPECT_EQ(small_dam_break(60, SimdLevel::best, 1, name), small_dam_break(60, SimdLevel::best, 2, name));
}

// The library's solver on the threads: its 2,000 particles are eight blocks, whose pairs are found
// and whose forces are worked out on two threads and summed on one, in pair order: the same bits
// as one thread, in every copy of the hot loops.
TEST(Sph, PairsOnTwoThreadsAreBitIdenticalToOneInEveryCopy) {
  std::string name;
  const std::uint64_t one = small_dam_break(60, SimdLevel::baseline, 1, name, false, SphMethod::pairs);
  for (const SimdLevel level : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
    EXPECT_EQ(small_dam_break(60, level, 2, name, false, SphMethod::pairs), one) << name;
    EXPECT_EQ(small_dam_break(60, level, 1, name, true, SphMethod::pairs), one) << name << " from the solver";
  }
}

// The two methods compute the same physics; only the order of the sums differs. On a dam break
// partway (dense bulk, splashing surface, cohesion on, one particle alone) every density and
// acceleration agrees to float rounding.
TEST(Sph, PairsAgreeWithNeighbourLists) {
  SphParams params = test_params();
  params.gravity = {0.0f, -9.81f, 0.0f};
  params.cohesion = 1.0f;
  params.clamp_negative_pressure = false;
  const ParticleArrays p = dam_break_partway(params, 40);
  NeighbourListSolver lists(params);
  ParticleArrays by_lists = p, by_pairs = p;
  lists.compute(by_lists.particles(), by_lists.forces());
  SphSolver pairs(params);
  pairs.compute(by_pairs.particles(), by_pairs.forces());
  EXPECT_EQ(pairs.last_pair_count(), lists.last_pair_count());
  double scale = 0.0;  // the typical SPH acceleration, gravity taken out
  for (std::size_t i = 0; i < p.size(); ++i) scale = std::max(scale, std::abs(double(by_lists.ay[i]) + 9.81));
  ASSERT_GT(scale, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(by_pairs.density[i], by_lists.density[i], 1e-5f * by_lists.density[i]) << i;
    // p = k (ρ − ρ0): the density's tolerance, times k
    EXPECT_NEAR(by_pairs.pressure[i], by_lists.pressure[i], params.stiffness * 1e-5f * by_lists.density[i]) << i;
    for (const auto a : {&ParticleArrays::ax, &ParticleArrays::ay, &ParticleArrays::az})
      EXPECT_NEAR((by_pairs.*a)[i], (by_lists.*a)[i], 1e-4 * scale) << i;
  }
  EXPECT_EQ(by_pairs.ay.back(), params.gravity[1]);  // alone: gravity only
  EXPECT_EQ(by_pairs.ax.back(), 0.0f);
}

// Particles piled onto one point (every pair a neighbour): with pairs, a particle that finds more
// than max_pairs_per_particle is a clear error, on one thread and on two (raised on the caller's
// thread, not on a worker), and the pairs kept until then stay within that bound.
// Particles piled onto one point (every pair a neighbour) would make the neighbour buffers grow
// as n². Each limit (pairs ahead, neighbours listed, candidates searched) is a std::length_error
// on the caller's thread for any thread count, naming the limit, with the memory still bounded.
TEST(Sph, ParticlesPiledOntoOnePointAreAClearErrorForEitherMethod) {
  struct Case {
    SphMethod method;
    int particles;
    const char* limit;  // what the message names
  };
  const Case cases[] = {
      {SphMethod::pairs, 3000, "ahead of it"},                  // max_pairs_per_particle
      {SphMethod::neighbour_lists, 1500, "neighbours within"},  // max_neighbours_per_particle
      {SphMethod::pairs, 9000, "particles in the cells"},       // max_candidates_per_particle
      {SphMethod::neighbour_lists, 9000, "particles in the cells"},
  };
  for (const Case& c : cases) {
    ParticleArrays p;
    for (int i = 0; i < c.particles; ++i) p.push(0.5f, 0.5f, 0.5f + 1e-7f * static_cast<float>(i % 3));
    for (const unsigned threads : {1u, 2u, 3u}) {
      SCOPED_TRACE(std::to_string(c.particles) + " particles, " + std::to_string(threads) + " thread(s), " +
                   name_of(c.method));
      WorkerPool pool(threads);
      with_solver(c.method, test_params(), [&](auto& solver) {
        try {
          solver.compute(p.particles(), p.forces(), &pool);
          ADD_FAILURE() << "no error";
        } catch (const std::length_error& e) {
          EXPECT_NE(std::string(e.what()).find(c.limit), std::string::npos) << e.what();
        }
        // Bounded by what each particle may keep (a few KB), not by n² entries.
        EXPECT_LT(solver.scratch_bytes(), p.size() * 4500) << solver.scratch_bytes();
      });
    }
  }
}

TEST(Sph, ParticlesBelowTheLimitsAreSolvedWithNoError) {
  // 200 piled particles: every pair a neighbour, but each limit holds.
  ParticleArrays p;
  for (int i = 0; i < 200; ++i) p.push(0.5f, 0.5f, 0.5f + 1e-7f * static_cast<float>(i % 3));
  for (const SphMethod method : {SphMethod::pairs, SphMethod::neighbour_lists}) {
    WorkerPool pool(2);
    with_solver(method, test_params(), [&](auto& solver) {
      EXPECT_NO_THROW(solver.compute(p.particles(), p.forces(), &pool));
      EXPECT_EQ(solver.last_pair_count(), 200u * 199u);  // ordered pairs, either method
    });
  }
}

TEST(Sph, TooManyParticlesForOneSolveIsAClearError) {
  SphSolver solver(test_params());
  SphParticles in;  // nothing is read before the count is checked
  in.n = SphSolver::max_particles + 1;
  EXPECT_THROW(solver.compute(in, SphForces{}), std::length_error);
}

TEST(Sph, StableSubstepMeetsTheCflCondition) {
  SphParams params = test_params();
  params.stiffness = 100.0f;  // c = 10 m/s
  params.viscosity = 0.0f;
  EXPECT_FLOAT_EQ(stable_substep(params, 0.0f), 0.4f * 0.02f / 10.0f);
  EXPECT_LT(stable_substep(params, 5.0f), stable_substep(params, 0.0f));
}

}  // namespace
