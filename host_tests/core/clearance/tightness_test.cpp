// Conservativeness and tightness of the sphere clearance (method §2) against
// exact distances to analytic obstacles.
//
// Maps are built from the exact distance at each voxel centre
// (floor(d / δ), saturated at 255; host_tests/reference/analytic_scene.hpp).
// For random spheres (c, r) with c in the map:
//   exact    = d(c) - r
//   reported = SphereClearanceUm = V(c) * δ - ceil(ρ√3/2) - r
// and we assert
//   reported <= exact                              always (safety), and
//   reported >= exact - (2 * hd + δ + 2 µm)        when V(c) < 255,
// hd = half_diagonal_um = ceil(ρ√3/2). The issue text asked for
// exact - (ρ√3/2 + δ); no conservative estimator that is constant on a voxel
// (one lookup) can meet that: inside one voxel d can change by the whole
// diagonal ρ√3, and a safe constant must sit at the voxel's minimum. The
// DiagonalHalfSpace tests below show it for the implementation and for any
// such estimator. What we can say about ρ√3/2 + δ is statistical: the
// fraction of random samples within it is measured and asserted below
// (kMinFractionWithinHalfDiagonalPlusStep).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/clearance/clearance.hpp"
#include "host_tests/reference/analytic_scene.hpp"

namespace {

using ref::Ball;
using ref::Box;
using ref::HalfSpace;
using ref::Scene;

constexpr int kSamplesPerScene = 25000;  // x 5 scenes = 125000 spheres
constexpr std::int32_t kMaxRadiusUm = 500000;

// Fraction of unsaturated samples whose slack is within ρ√3/2 + δ. Measured
// (seeded, see the printed table): 57.6 % to 69.4 % per scene, 63.0 %
// overall. It cannot be near 100 %: a uniformly random centre sits anywhere
// in its voxel, so the slack is hd + (the centre's offset from the voxel
// centre along the distance gradient, a sum of up to three uniform terms of
// ±ρ/2) + (d(voxel centre) - code * δ, in [0, δ)); its mean is about
// ρ√3/2 + δ/2 (measured 139 mm at ρ = 15 cm, δ = 2 cm), so only the samples
// whose offset points towards the obstacle land within ρ√3/2 + δ.
constexpr double kMinFractionWithinHalfDiagonalPlusStep = 0.50;
constexpr double kMinFractionOverall = 0.58;

struct SceneCase {
  std::string name;
  Scene scene;
  core::VoxelGridGeometry geometry;
};

core::VoxelGridGeometry Grid(std::uint16_t n, std::int32_t rho, std::int32_t step, core::Vec3Um origin = {0, 0, 0}) {
  return {n, n, n, origin, rho, step};
}

std::vector<SceneCase> Scenes() {
  std::vector<SceneCase> cases;
  {
    // The worst case for a voxel estimate: the gradient along the diagonal.
    Scene s;
    s.Add(HalfSpace{ref::Normalised({1, 1, 1}), 6.0e6});
    cases.push_back({"diagonal half-space", s, Grid(32, 150000, 20000)});
  }
  {
    std::mt19937_64 rng(0x41u);
    std::normal_distribution<double> g(0.0, 1.0);
    Scene s;
    for (int n = 0; n < 3; ++n) {
      const ref::Vec3 normal = ref::Normalised({g(rng), g(rng), g(rng)});
      // Put each plane 1.5 m from the map centre, so it cuts the map.
      const ref::Vec3 centre{1.6e6, 1.6e6, 1.6e6};
      s.Add(HalfSpace{normal, ref::Dot(normal, centre) + 1.5e6});
    }
    cases.push_back({"random half-spaces (odd ρ)", s, Grid(32, 100001, 20000, {-3, 7, 0})});
  }
  {
    Scene s;
    s.Add(Box{{1.0e6, 1.0e6, 0.0}, {2.0e6, 2.5e6, 1.2e6}});
    s.Add(Box{{3.0e6, 0.5e6, 2.0e6}, {3.4e6, 4.0e6, 2.6e6}});
    cases.push_back({"two boxes", s, Grid(30, 150000, 20000, {-100000, -100000, -100000})});
  }
  {
    Scene s;
    s.Add(Ball{{1.9e6, 2.1e6, 2.0e6}, 1.0e6});
    cases.push_back({"ball (odd ρ)", s, Grid(33, 120001, 15000)});
  }
  {
    // A corner stencil of the paper: floor, wall, plus a box and a ball.
    Scene s;
    s.Add(HalfSpace{{0, 0, -1}, -0.6e6});  // floor: z <= 0.6 m
    s.Add(HalfSpace{{1, 0, 0}, 4.0e6});    // wall: x >= 4 m
    s.Add(Box{{1.0e6, 3.0e6, 0.0}, {1.8e6, 3.6e6, 2.0e6}});
    s.Add(Ball{{2.5e6, 1.5e6, 3.0e6}, 0.4e6});
    cases.push_back({"corner stencil + box + ball", s, Grid(32, 150000, 20000)});
  }
  return cases;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto idx = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  return v[idx];
}

TEST(Tightness, MapsHonourTheirContract) {
  // The builder's codes satisfy code * δ <= d(CentreOf(v)) with the core's
  // own CentreOf, so the tests below test the clearance, not the builder.
  for (const SceneCase& c : Scenes()) {
    const ref::OwnedMap owned = ref::BuildMap(c.scene, c.geometry);
    const core::VoxelMapView map = owned.View();
    const auto& g = c.geometry;
    for (std::uint32_t k = 0; k < g.nz; ++k)
      for (std::uint32_t j = 0; j < g.ny; ++j)
        for (std::uint32_t i = 0; i < g.nx; ++i) {
          const double d = c.scene.DistanceUm(ref::ToRef(map.CentreOf({i, j, k})));
          const std::uint8_t code = map.CodeAt({i, j, k});
          ASSERT_LE(code * static_cast<double>(g.code_step_um), d) << c.name;
          if (code < 255) {
            ASSERT_GE((code + 1) * static_cast<double>(g.code_step_um), d - 1e-6) << c.name;  // and tight
          }
        }
  }
}

TEST(Tightness, RandomSpheresAreConservativeAndWithinTheBudget) {
  std::mt19937_64 rng(0x42u);
  std::size_t total = 0, total_unsaturated = 0, total_within = 0;
  std::vector<double> all_slack;
  std::printf("%-30s %8s %8s %9s %9s %9s %9s %8s\n", "scene", "samples", "unsat", "mean/um", "p99/um", "max/um",
              "bound/um", "within");
  for (const SceneCase& c : Scenes()) {
    const ref::OwnedMap owned = ref::BuildMap(c.scene, c.geometry);
    const core::VoxelMapView map = owned.View();
    const auto& g = c.geometry;
    const double rho = g.voxel_um;
    const double delta = g.code_step_um;
    const double hd = map.half_diagonal_um();
    const double budget = 2 * hd + delta + 2;                     // provable, per sample
    const double issue_bound = rho * std::sqrt(3.0) / 2 + delta;  // the issue's figure
    std::vector<double> slack;
    std::size_t within = 0;
    core::WorkCounter work;
    for (int n = 0; n < kSamplesPerScene; ++n) {
      const core::Vec3Um c_um{
          g.origin_um.x +
              static_cast<std::int32_t>(rng() % (std::uint64_t{g.nx} * static_cast<std::uint64_t>(g.voxel_um))),
          g.origin_um.y +
              static_cast<std::int32_t>(rng() % (std::uint64_t{g.ny} * static_cast<std::uint64_t>(g.voxel_um))),
          g.origin_um.z +
              static_cast<std::int32_t>(rng() % (std::uint64_t{g.nz} * static_cast<std::uint64_t>(g.voxel_um)))};
      const auto r_um = static_cast<std::int32_t>(rng() % (kMaxRadiusUm + 1));
      const double exact = c.scene.DistanceUm(ref::ToRef(c_um)) - r_um;
      const std::uint32_t reads_before = work.voxel_reads;
      const std::int32_t reported = core::SphereClearanceUm(map, c_um, r_um, work);
      ASSERT_EQ(work.voxel_reads, reads_before + 1);  // O(1): one voxel read
      ASSERT_NE(reported, core::kOutsideMapClearanceUm) << c.name;
      // Safety: never above the truth.
      ASSERT_LE(reported, exact + 1e-6) << c.name << " centre " << c_um.x << "," << c_um.y << "," << c_um.z;
      if (map.CodeAtPoint(c_um) == core::kCodeMax) continue;  // "at least 255 δ": no tightness claim
      const double s = exact - reported;
      ASSERT_LE(s, budget) << c.name << " centre " << c_um.x << "," << c_um.y << "," << c_um.z;
      slack.push_back(s);
      if (s <= issue_bound) ++within;
    }
    const double frac = slack.empty() ? 0 : static_cast<double>(within) / static_cast<double>(slack.size());
    double mean = 0;
    for (const double s : slack) mean += s;
    if (!slack.empty()) mean /= static_cast<double>(slack.size());
    std::printf("%-30s %8d %8zu %9.0f %9.0f %9.0f %9.0f %7.1f%%  (rho %d, delta %d, rho*sqrt3/2+delta %.0f)\n",
                c.name.c_str(), kSamplesPerScene, slack.size(), mean, Percentile(slack, 0.99), Percentile(slack, 1.0),
                budget, 100 * frac, g.voxel_um, g.code_step_um, issue_bound);
    EXPECT_GT(slack.size(), static_cast<std::size_t>(kSamplesPerScene / 4)) << c.name << ": too many saturated";
    EXPECT_GE(frac, kMinFractionWithinHalfDiagonalPlusStep) << c.name;
    total += kSamplesPerScene;
    total_unsaturated += slack.size();
    total_within += within;
    all_slack.insert(all_slack.end(), slack.begin(), slack.end());
  }
  double mean = 0;
  for (const double s : all_slack) mean += s;
  mean /= static_cast<double>(all_slack.size());
  const double frac = static_cast<double>(total_within) / static_cast<double>(total_unsaturated);
  std::printf("all: %zu spheres, %zu unsaturated; slack mean %.0f um, p99 %.0f um; within rho*sqrt3/2+delta: %.1f%%\n",
              total, total_unsaturated, mean, Percentile(all_slack, 0.99), 100 * frac);
  EXPECT_GE(total, 100000u);
  EXPECT_GE(frac, kMinFractionOverall);
}

TEST(Tightness, PointsOutsideTheMapReportOutside) {
  std::mt19937_64 rng(0x43u);
  const SceneCase c = Scenes().back();
  const ref::OwnedMap owned = ref::BuildMap(c.scene, c.geometry);
  const core::VoxelMapView map = owned.View();
  const auto& g = c.geometry;
  const std::int64_t extent = std::int64_t{g.nx} * g.voxel_um;
  core::WorkCounter work;
  for (int n = 0; n < 20000; ++n) {
    // Inside on two axes, outside (by 1 µm to 10 m) on the third.
    std::int64_t p[3];
    for (auto& v : p) v = static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(extent));
    const int axis = static_cast<int>(rng() % 3);
    const auto beyond = static_cast<std::int64_t>(1 + rng() % 10000000);
    p[axis] = (rng() & 1) ? -beyond : extent - 1 + beyond;
    const core::Vec3Um c_um{static_cast<std::int32_t>(p[0]), static_cast<std::int32_t>(p[1]),
                            static_cast<std::int32_t>(p[2])};
    ASSERT_EQ(core::SphereClearanceUm(map, c_um, static_cast<std::int32_t>(rng() % kMaxRadiusUm), work),
              core::kOutsideMapClearanceUm);
  }
  EXPECT_EQ(work.voxel_reads, 0u);
}

// For n = (1,1,1)/√3 the distance grows by ρ√3 from a voxel's corner nearest
// the obstacle to the opposite one. Any conservative value C(v) that is
// constant on a voxel must satisfy C(v) <= min over the voxel of d, so at the
// far corner its slack is at least max d - min d. Over the integer points of
// a voxel, [o, o + ρ - 1]^3, that is (ρ - 1)√3 >= ρ√3 - 2 µm.
TEST(Tightness, DiagonalHalfSpaceAnyVoxelConstantEstimatorHasSlackNearRhoSqrt3) {
  const SceneCase c = Scenes().front();
  const auto& g = c.geometry;
  const double rho = g.voxel_um;
  int voxels_checked = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const ref::Vec3 lo{static_cast<double>(i) * rho, static_cast<double>(j) * rho, static_cast<double>(k) * rho};
        const ref::Vec3 hi = lo + ref::Vec3{rho - 1, rho - 1, rho - 1};
        const double d_far = c.scene.DistanceUm(lo);   // the corner away from the obstacle
        const double d_near = c.scene.DistanceUm(hi);  // the corner towards it
        if (d_near <= 0) continue;                     // the voxel touches the obstacle
        ++voxels_checked;
        // Min and max of d over the voxel's integer points sit at those two
        // corners (d is linear there); any safe constant is <= d_near.
        ASSERT_NEAR(d_far - d_near, (rho - 1) * std::sqrt(3.0), 1e-3);
        ASSERT_GE(d_far - d_near, rho * std::sqrt(3.0) - 2);
      }
  EXPECT_GT(voxels_checked, 1000);
}

TEST(Tightness, DiagonalHalfSpaceImplementedSlackExceedsTheIssueBound) {
  const SceneCase c = Scenes().front();
  const ref::OwnedMap owned = ref::BuildMap(c.scene, c.geometry);
  const core::VoxelMapView map = owned.View();
  const auto& g = c.geometry;
  const double rho = g.voxel_um;
  const double issue_bound = rho * std::sqrt(3.0) / 2 + g.code_step_um;
  int exceeded = 0, voxels = 0;
  double worst = 0;
  core::WorkCounter work;
  for (std::uint32_t k = 0; k < g.nz; ++k)
    for (std::uint32_t j = 0; j < g.ny; ++j)
      for (std::uint32_t i = 0; i < g.nx; ++i) {
        if (map.CodeAt({i, j, k}) == core::kCodeMax) continue;
        const core::Vec3Um far{static_cast<std::int32_t>(i) * g.voxel_um, static_cast<std::int32_t>(j) * g.voxel_um,
                               static_cast<std::int32_t>(k) * g.voxel_um};
        const core::Vec3Um near{far.x + g.voxel_um - 1, far.y + g.voxel_um - 1, far.z + g.voxel_um - 1};
        if (c.scene.DistanceUm(ref::ToRef(near)) <= 0) continue;
        ++voxels;
        const double exact = c.scene.DistanceUm(ref::ToRef(far));
        const double slack = exact - core::PointClearanceUm(map, far, work);
        worst = std::max(worst, slack);
        // Still conservative and within the provable budget...
        ASSERT_GE(slack, 0);
        ASSERT_LE(slack, 2.0 * map.half_diagonal_um() + g.code_step_um + 2);
        // ...but beyond ρ√3/2 + δ, at every such voxel: at least ρ√3 - 2.
        ASSERT_GE(slack, rho * std::sqrt(3.0) - 2);
        if (slack > issue_bound) ++exceeded;
      }
  std::printf(
      "diagonal half-space: %d voxels, slack at the far corner > rho*sqrt3/2+delta (%.0f um) in %d; "
      "worst %.0f um\n",
      voxels, issue_bound, exceeded, worst);
  EXPECT_GT(voxels, 1000);
  EXPECT_EQ(exceeded, voxels);
}

}  // namespace
