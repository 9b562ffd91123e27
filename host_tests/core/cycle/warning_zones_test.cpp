// Warning zones (core/cycle/warning_zones.hpp) against exact geometry: a
// link of spheres swept over an analytic floor and box on a synthetic map.
// The zone from the culled clearance (exact below k + w) is never less
// severe than the zone of the true distance, and away from the boundaries by
// more than the map's error budget it is exactly the true zone.
#include "core/cycle/warning_zones.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/clearance/evaluator.hpp"
#include "host_tests/core/filter/filter_rig.hpp"

namespace {

using filter_test::M;
using filter_test::PointM;

constexpr std::int32_t kK = 100000;     // 10 cm
constexpr std::int32_t kBand = 200000;  // 20 cm
constexpr std::int32_t kRadius = 50000;

int Severity(core::Zone z) { return static_cast<int>(z); }

TEST(WarningZones, TheBoundariesAreKAndKPlusWAndBelongToTheSevererZone) {
  EXPECT_EQ(core::ClassifyZone(kK, kK, kBand), core::Zone::kStop);
  EXPECT_EQ(core::ClassifyZone(kK - 1, kK, kBand), core::Zone::kStop);
  EXPECT_EQ(core::ClassifyZone(INT32_MIN, kK, kBand), core::Zone::kStop);
  EXPECT_EQ(core::ClassifyZone(kK + 1, kK, kBand), core::Zone::kWarning);
  EXPECT_EQ(core::ClassifyZone(kK + kBand, kK, kBand), core::Zone::kWarning);
  EXPECT_EQ(core::ClassifyZone(kK + kBand + 1, kK, kBand), core::Zone::kClear);
  EXPECT_EQ(core::ClassifyZone(INT32_MAX, 5000000, core::kMaxWarningBandUm), core::Zone::kClear);
  // w = 0: no warning zone at all.
  EXPECT_EQ(core::ClassifyZone(kK, kK, 0), core::Zone::kStop);
  EXPECT_EQ(core::ClassifyZone(kK + 1, kK, 0), core::Zone::kClear);
}

TEST(WarningZones, PackedPerLinkAndTheWorstIsTheLamp) {
  std::int32_t link_um[core::kMaxLinks];
  for (auto& v : link_um) v = INT32_MAX;
  link_um[1] = kK + 5;  // warning
  link_um[4] = kK;      // stop
  const std::uint16_t zones = core::PackZones(link_um, kK, kBand);
  EXPECT_EQ(core::LinkZone(zones, 0), core::Zone::kClear);
  EXPECT_EQ(core::LinkZone(zones, 1), core::Zone::kWarning);
  EXPECT_EQ(core::LinkZone(zones, 4), core::Zone::kStop);
  EXPECT_EQ(core::LinkZone(zones, 9), core::Zone::kClear);  // no such link
  EXPECT_EQ(zones, (1u << 2) | (2u << 8));
  EXPECT_EQ(core::WorstZone(zones), core::Zone::kStop);
  link_um[4] = INT32_MAX;
  EXPECT_EQ(core::WorstZone(core::PackZones(link_um, kK, kBand)), core::Zone::kWarning);
  EXPECT_EQ(core::WorstZone(core::kAllZonesUnknown), core::Zone::kUnknown);
  EXPECT_EQ(core::WorstZone(0), core::Zone::kClear);
}

// A 4 m cube at ρ = 4 cm, δ = 4 mm: error budget ρ√3 + δ + 1 µm = 73 283 µm.
core::VoxelGridGeometry FineGrid() { return {100, 100, 100, {0, 0, 0}, 40000, 4000}; }
constexpr double kBudgetUm = 40000 * 1.7320508075688772 + 4000 + 1;

TEST(WarningZones, SweptOverAFloorAndABoxTheZonesAreConservativeAndExactAwayFromTheBoundaries) {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{0, 0, -1}, -1.0e6});                  // solid where z <= 1 m
  scene.Add(ref::Box{{2.6e6, 0.0, 0.0}, {4.0e6, 4.0e6, 1.8e6}});  // a block beside the sweep
  filter_test::Rig rig(ref::BuildMap(scene, FineGrid()));
  // 24 spheres in a line: two clusters, so culling has something to skip.
  std::vector<core::SphereUm> spheres;
  for (int s = 0; s < 24; ++s) spheres.push_back({{M(0.03) * s, 0, 0}, kRadius});
  const std::uint32_t link = rig.AddLink(spheres, core::LinkMode::kSlippery, PointM(0.8, 2.0, 1.5));
  const core::ManipulatorModel model = rig.Model();
  core::ClearanceEvaluator culled(rig.map(), model, core::ClearancePath::kCulled);
  core::ClearanceEvaluator exact(rig.map(), model, core::ClearancePath::kExact);

  int seen[3] = {0, 0, 0};
  for (int ix = 0; ix < 12; ++ix) {
    for (int iz = 0; iz < 150; ++iz) {
      const core::PoseUm pose{core::kIdentityQ30, PointM(0.6 + 0.08 * ix, 2.0, 1.03 + 0.006 * iz)};
      double true_um = 1e300;
      for (const core::SphereUm& s : spheres) {
        const ref::Vec3 c = ref::ToRef(core::Add(s.centre_um, pose.translation_um));
        true_um = std::min(true_um, scene.DistanceUm(c) - s.radius_um);
      }
      core::WorkCounter work;
      const std::int32_t v = culled.Link(link, pose, kK + kBand, work);
      const std::int32_t e = exact.Link(link, pose, 0, work);
      ASSERT_LE(v, true_um) << ix << "," << iz;  // a lower bound of the true distance
      if (e < kK + kBand) {
        ASSERT_EQ(v, e) << "exact below k + w: " << ix << "," << iz;
      }
      const core::Zone zone = core::ClassifyZone(v, kK, kBand);
      const core::Zone truth = true_um <= kK           ? core::Zone::kStop
                               : true_um <= kK + kBand ? core::Zone::kWarning
                                                       : core::Zone::kClear;
      ASSERT_GE(Severity(zone), Severity(truth)) << "never less severe: " << ix << "," << iz << " v " << v;
      if (true_um - kBudgetUm > kK + kBand) {
        ASSERT_EQ(zone, core::Zone::kClear) << ix << "," << iz;
      }
      if (true_um - kBudgetUm > kK && true_um <= kK + kBand) {
        ASSERT_EQ(zone, core::Zone::kWarning) << ix << "," << iz;
      }
      ++seen[Severity(zone)];
    }
  }
  // The sweep crossed both boundaries, many times.
  EXPECT_GT(seen[0], 100);
  EXPECT_GT(seen[1], 100);
  EXPECT_GT(seen[2], 50);
}

}  // namespace

namespace {

// The filter with every pass exact below `exact_below_um` (0: k), culled as the cycle's passes are.
core::FilterResult CulledFilter(filter_test::Rig& rig, std::uint32_t link, const core::Vec3Um& command_um,
                                std::int32_t exact_below_um) {
  const core::ManipulatorModel model = rig.Model();
  const std::vector<core::PoseUm> poses = rig.Poses();
  core::TranslateOneLink motion{poses.data(), model.link_count, link};
  const core::PoseProvider provider(motion);
  core::ClearanceEvaluator clearance(rig.map(), model, core::ClearancePath::kCulled);
  const core::FilterSettings settings{kK, link, core::SlideRule::kMaskThenTangent, exact_below_um};
  return core::FilterCommand(clearance, poses.data(), command_um, settings, provider, rig.workspace());
}

TEST(WarningZones, RaisingThePassesThresholdToKPlusWChangesNoDecisionOfTheFilter) {
  ref::Scene scene;
  scene.Add(ref::HalfSpace{{0, 0, -1}, -1.0e6});
  scene.Add(ref::Box{{2.6e6, 0.0, 0.0}, {4.0e6, 4.0e6, 1.6e6}});
  filter_test::Rig rig(ref::BuildMap(scene, FineGrid()));
  std::vector<core::SphereUm> spheres;
  for (int s = 0; s < 24; ++s) spheres.push_back({{M(0.03) * s, 0, 0}, kRadius});
  const std::uint32_t link = rig.AddLink(spheres, core::LinkMode::kSlippery, PointM(1.0, 2.0, 1.5));
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::int32_t> step(-60000, 60000);
  int slid = 0, stuck_or_zero = 0, raised = 0;
  for (int i = 0; i < 600; ++i) {
    rig.links()[link].pose.translation_um = PointM(0.8 + 0.002 * (i % 500), 2.0, 1.12 + 0.0015 * (i % 300));
    const core::Vec3Um command{step(rng), step(rng), step(rng) - 20000};
    const core::FilterResult at_k = CulledFilter(rig, link, command, 0);
    const core::FilterResult at_kw = CulledFilter(rig, link, command, kK + kBand);
    ASSERT_EQ(at_k.outcome, at_kw.outcome) << i;
    ASSERT_EQ(at_k.command_um, at_kw.command_um) << i;
    ASSERT_EQ(at_k.contact_spheres, at_kw.contact_spheres) << i;
    // The same value below k; above it the higher threshold's is never lower (more exact).
    if (at_k.accepted.link_um[link] < kK) {
      ASSERT_EQ(at_k.accepted.link_um[link], at_kw.accepted.link_um[link]) << i;
    } else {
      ASSERT_GE(at_kw.accepted.link_um[link], at_k.accepted.link_um[link]) << i;
      raised += at_kw.accepted.link_um[link] > at_k.accepted.link_um[link] ? 1 : 0;
    }
    slid += core::IsSlide(at_k.outcome) ? 1 : 0;
    stuck_or_zero += core::Moves(at_k.outcome) ? 0 : 1;
  }
  EXPECT_GT(slid, 30) << "the sweep slides along the floor";
  EXPECT_GT(600 - slid - stuck_or_zero, 30) << "and moves freely above it";
  // Culled at k, a link value in the warning band can be a cluster's loose bound; at k + w it is exact.
  EXPECT_GT(raised, 0) << "the higher threshold changed some reported value";
}

}  // namespace
