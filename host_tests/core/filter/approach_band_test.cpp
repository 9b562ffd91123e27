// Fractional λ (core/filter/approach_band.hpp): in the band [k, k + b] the
// components towards an obstacle slow with the clearance, the others keep
// their speed, nothing ever grows, and together with the unchanged filter
// the sphere never comes closer than k by the exact geometry.
#include "core/filter/approach_band.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include "host_tests/core/filter/filter_rig.hpp"

namespace {

using core::LinkMode;
using core::Vec3Um;
using filter_test::PointM;
using filter_test::Rig;

constexpr std::int32_t kK = 100000;       // 10 cm
constexpr std::int32_t kBand = 300000;    // 30 cm
constexpr std::int32_t kRadius = 150000;  // the sphere
constexpr double kFloorZUm = 1.0e6;       // solid where z <= 1 m

core::ApproachResult Band(Rig& rig, std::uint32_t link, const Vec3Um& command, std::int32_t band_um = kBand) {
  const core::ManipulatorModel model = rig.Model();
  const std::vector<core::PoseUm> poses = rig.Poses();
  core::ClearanceEvaluator clearance(rig.map(), model, core::ClearancePath::kExact);
  core::WorkCounter work;
  return core::SlowTowardsObstacles(clearance, poses.data(), command, {kK, link, core::SlideRule::kMaskThenTangent},
                                    band_um, rig.workspace(), work);
}

ref::Scene Floor() {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{0, 0, -1}, -kFloorZUm});
  return scene;
}

TEST(ApproachBand, AboveAFloorOnlyTheDownwardComponentSlowsAndItSlowsWithHeight) {
  Rig rig(ref::BuildMap(Floor(), filter_test::StandardGrid()));
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.05, 2.05, 1.9));
  const Vec3Um down{40000, -30000, -50000};
  std::int32_t last_z = down.z;
  int slowed = 0;
  for (int step = 0; step < 80; ++step) {
    // 1.75 m down to 1.355 m: the map's clearance (exact minus ρ√3/2 + δ)
    // from above the band to just above k.
    rig.links()[link].pose.translation_um.z = filter_test::M(1.75) - step * 5000;
    const core::ApproachResult r = Band(rig, link, down);
    EXPECT_EQ(r.command_um.x, down.x) << step;  // along the floor: never slowed
    EXPECT_EQ(r.command_um.y, down.y) << step;
    EXPECT_LE(r.command_um.z, 0) << step;
    EXPECT_GE(r.command_um.z, down.z) << step;  // never faster
    EXPECT_GE(r.command_um.z, last_z) << step;  // slower the lower it is
    EXPECT_LE(r.scale, core::kApproachScaleFull);
    if (r.command_um.z != down.z) ++slowed;
    last_z = r.command_um.z;
    // Upward, the same place: not slowed at all.
    const core::ApproachResult up = Band(rig, link, {0, 0, 50000});
    EXPECT_EQ(up.command_um, (Vec3Um{0, 0, 50000})) << step;
  }
  EXPECT_GT(slowed, 20) << "the sweep crossed the band";
  EXPECT_GT(last_z, down.z / 10) << "near k the descent is almost stopped";
}

TEST(ApproachBand, OutsideTheBandOrWithoutOneNothingChanges) {
  Rig rig(ref::BuildMap(Floor(), filter_test::StandardGrid()));
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.05, 2.05, 2.5));
  const Vec3Um down{0, 0, -50000};
  EXPECT_EQ(Band(rig, link, down).command_um, down);  // far above the band
  EXPECT_EQ(Band(rig, link, down).scale, core::kApproachScaleFull);
  rig.links()[link].pose.translation_um.z = filter_test::M(1.5);
  EXPECT_NE(Band(rig, link, down).command_um, down);              // in the band
  EXPECT_EQ(Band(rig, link, down, 0).command_um, down);           // b = 0: today's behaviour
  rig.links()[link].pose.translation_um.z = filter_test::M(1.2);  // below k: the filter's rules alone
  EXPECT_EQ(Band(rig, link, down).command_um, down);
  EXPECT_EQ(Band(rig, link, {0, 0, 0}).command_um, (Vec3Um{0, 0, 0}));
}

TEST(ApproachBand, NeverIncreasesAComponentOnRandomMaps) {
  std::mt19937_64 rng(0xBA4Du);
  constexpr std::uint16_t n = 16;
  int scaled = 0;
  for (int trial = 0; trial < 300; ++trial) {
    ref::OwnedMap m = filter_test::HandBuiltMap({n, n, n, {0, 0, 0}, 100000, 10000}, 0);
    for (auto& c : m.codes) c = static_cast<std::uint8_t>(10 + rng() % 40);
    Rig rig(std::move(m));
    std::vector<core::SphereUm> spheres;
    for (int s = 0; s < 4; ++s) {
      spheres.push_back(
          {{static_cast<std::int32_t>(rng() % 200000) - 100000, static_cast<std::int32_t>(rng() % 200000) - 100000, 0},
           static_cast<std::int32_t>(50000 + rng() % 100000)});
    }
    const std::uint32_t link = rig.AddLink(spheres, LinkMode::kSlippery, PointM(0.8, 0.8, 0.8));
    for (int c = 0; c < 10; ++c) {
      const Vec3Um cmd{static_cast<std::int32_t>(rng() % 100001) - 50000,
                       static_cast<std::int32_t>(rng() % 100001) - 50000,
                       static_cast<std::int32_t>(rng() % 100001) - 50000};
      const std::int32_t band = static_cast<std::int32_t>(rng() % 600000);
      const core::ApproachResult r = Band(rig, link, cmd, band);
      const std::int32_t in[3] = {cmd.x, cmd.y, cmd.z};
      const std::int32_t out[3] = {r.command_um.x, r.command_um.y, r.command_um.z};
      for (int a = 0; a < 3; ++a) {
        ASSERT_LE(std::abs(out[a]), std::abs(in[a])) << trial << "/" << c << " axis " << a;
        ASSERT_TRUE(out[a] == 0 || (out[a] > 0) == (in[a] > 0)) << trial << "/" << c << " axis " << a;
      }
      ASSERT_LE(r.scale, core::kApproachScaleFull);
      if (r.command_um != cmd) ++scaled;
    }
  }
  EXPECT_GT(scaled, 100) << "the random maps exercised the band";
}

TEST(ApproachBand, WithTheFilterTheDescentStopsAtKByTheExactGeometry) {
  const ref::Scene scene = Floor();
  Rig rig(ref::BuildMap(scene, filter_test::StandardGrid()));
  rig.SetSlideRule(core::SlideRule::kMaskThenTangent);
  const std::uint32_t link = rig.AddLink({{{0, 0, 0}, kRadius}}, LinkMode::kSlippery, PointM(2.05, 2.05, 1.8));
  const Vec3Um down{20000, 0, -40000};
  double last_step = 1e9;
  for (int cycle = 0; cycle < 200; ++cycle) {
    const core::ApproachResult slowed = Band(rig, link, down);
    const core::FilterResult f = rig.Filter(slowed.command_um, kK, link);
    if (core::Moves(f.outcome)) rig.Move(link, f.command_um);
    const core::Vec3Um c = rig.links()[link].pose.translation_um;
    const double exact = scene.DistanceUm(ref::ToRef(c)) - kRadius;
    ASSERT_GE(exact, kK) << "cycle " << cycle;
    last_step = std::abs(static_cast<double>(f.command_um.z));
  }
  EXPECT_LT(last_step, 5000) << "the downward speed has nearly vanished";
}

}  // namespace
