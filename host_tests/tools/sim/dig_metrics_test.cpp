// Dig metrics against a synthetic floor stencil, and the per-run figures
// (tools/sim/dig_metrics.hpp; docs/simulation.md, "Metrics").
#include "tools/sim/dig_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <unistd.h>

#include "sim_test_support.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace {

using sim_test::Vec3;
using tools::sim::ComputeRunMetrics;
using tools::sim::ComputeSoilVolumes;
using tools::sim::SoilModel;

// Cuts a band x in [2, 4], |y| <= 1 flat at height z.
void CutBand(SoilModel& soil, double z) { soil.SweepEdge({2, 0, z}, {0, 1, 0}, {4, 0, z}, {0, 1, 0}, 2.0); }

TEST(ColumnMeasure, BisectsEachChangeOfState) {
  const auto band = [](double z) { return z >= 0.3 && z <= 0.7; };
  EXPECT_NEAR(tools::sim::ColumnMeasureM(band, 0, 1, 0.1), 0.4, 2e-6);
  EXPECT_NEAR(tools::sim::ColumnMeasureM(band, 0.5, 2, 0.01), 0.2, 2e-6);
  EXPECT_EQ(tools::sim::ColumnMeasureM(band, 1, 0, 0.1), 0.0);  // empty interval
  EXPECT_THROW(tools::sim::ColumnMeasureM(band, 0, 1, 0), tools::ToolError);
}

TEST(DigMetrics, CuttingExactlyToTheFloorIsNotBeyond) {
  const tools::site::Site site = sim_test::FloorSite();
  SoilModel soil(site);
  CutBand(soil, -1.0);
  const auto v = ComputeSoilVolumes(soil, site);
  ASSERT_TRUE(v.has_stencil);
  EXPECT_GT(v.cut_area_m2, 4.0);
  EXPECT_LE(v.beyond_m3, 2e-6 * v.cut_area_m2);  // the bisection's resolution
  EXPECT_LE(v.beyond_m3, v.beyond_tolerance_m3);
  EXPECT_NEAR(v.beyond_tolerance_m3, 0.001 * v.cut_area_m2, 1e-12);
  EXPECT_NEAR(v.removed_m3, v.cut_area_m2 * 1.0, 1e-9);
}

TEST(DigMetrics, CuttingFiveCentimetresBelowTheFloorIsAreaTimesFiveCentimetres) {
  const tools::site::Site site = sim_test::FloorSite();
  SoilModel soil(site);
  CutBand(soil, -1.05);
  const auto v = ComputeSoilVolumes(soil, site);
  EXPECT_NEAR(v.beyond_m3, v.cut_area_m2 * 0.05, 2e-6 * v.cut_area_m2);
  EXPECT_NEAR(v.beyond_max_depth_m, 0.05, 2e-6);
  EXPECT_NEAR(static_cast<double>(v.beyond_cells) * 0.0025, v.cut_area_m2, 1e-9);
  EXPECT_GT(v.beyond_m3, v.beyond_tolerance_m3);
  tools::sim::DigMetrics d;
  d.soil = v;
  EXPECT_FALSE(d.BeyondWithinTolerance());
}

TEST(DigMetrics, TargetVolumeAndFractionRemoved) {
  const tools::site::Site site = sim_test::FloorSite();
  SoilModel soil(site);
  // The dig volume: 4 m x 4 m from the floor (z = -1) up to the ground.
  auto v = ComputeSoilVolumes(soil, site);
  EXPECT_NEAR(v.target_m3, 16.0, 1e-3);
  EXPECT_EQ(v.target_removed_m3, 0.0);
  EXPECT_EQ(v.target_fraction, 0.0);

  CutBand(soil, -1.0);
  v = ComputeSoilVolumes(soil, site);
  EXPECT_NEAR(v.target_removed_m3, v.cut_area_m2, 1e-4);
  EXPECT_NEAR(v.target_fraction, v.cut_area_m2 / 16.0, 1e-6);

  // Soil cut outside the stencil's footprint is neither target nor beyond.
  SoilModel outside(site);
  outside.SweepEdge({-1.5, 0, -0.5}, {0, 1, 0}, {-0.5, 0, -0.5}, {0, 1, 0}, 2.0);
  v = ComputeSoilVolumes(outside, site);
  EXPECT_GT(v.removed_m3, 0.5);
  EXPECT_EQ(v.target_removed_m3, 0.0);
  EXPECT_EQ(v.beyond_m3, 0.0);
}

TEST(DigMetrics, SiteWithoutStencilHasNoTargetAndNothingBeyond) {
  tools::site::Site site = sim_test::FloorSite();
  site.obstacles.erase(site.obstacles.begin());  // keep only the building
  SoilModel soil(site);
  CutBand(soil, -1.5);
  const auto v = ComputeSoilVolumes(soil, site);
  EXPECT_FALSE(v.has_stencil);
  EXPECT_EQ(v.beyond_m3, 0.0);
  EXPECT_EQ(v.target_m3, 0.0);
  EXPECT_GT(v.removed_m3, 5.0);
}

// A machine whose house carries one sphere 1 m out from the swing axis, and
// a box 2 m out along x: the house's clearance is smallest at swing 0.
tools::sim::RunTrace SwingTrace() {
  tools::sim::RunTrace t = sim_test::EmptyTrace();
  t.link_spheres = {{sim_test::Sphere(0, 0, 0.5, 0.5)}, {sim_test::Sphere(1.0, 0, 0, 0.2)}, {}, {}, {}};
  for (int deg = -60; deg <= 60; ++deg) {
    tools::sim::TraceSample s{};
    s.actual.q[core::kSwing] = sim_test::Deg(deg);
    s.actual.q[core::kBoom] = sim_test::Deg(40);
    s.actual.q[core::kStick] = sim_test::Deg(-100);
    s.actual.q[core::kBucket] = sim_test::Deg(-30);
    const auto poses = core::ForwardKinematics(t.params, s.actual);
    s.teeth_m = {poses.teeth_um.x * 1e-6, poses.teeth_um.y * 1e-6, poses.teeth_um.z * 1e-6};
    for (auto& c : s.telemetry.link_clearance_um) c = 5'000'000;
    s.telemetry.cycle = static_cast<std::uint32_t>(t.samples.size());
    t.samples.push_back(s);
  }
  return t;
}

tools::site::Site BoxSite() {
  tools::site::Site site;
  site.name = "box";
  site.grid.origin_m = {-5, -5, -2};
  site.grid.extent_m = {10, 10, 6};
  site.obstacles.push_back(std::make_unique<sim_test::FakeBox>(Vec3{2, -0.5, 0}, Vec3{3, 0.5, 2}));
  return site;
}

TEST(RunMetrics, ExactClearanceMinimaPerLink) {
  const tools::sim::RunTrace trace = SwingTrace();
  const tools::site::Site site = BoxSite();
  tools::sim::MetricsOptions o;
  o.clearance_every_cycles = 1;
  const auto m = ComputeRunMetrics(trace, site, o);
  ASSERT_EQ(m.links.size(), 5u);
  EXPECT_NEAR(m.links[0].true_min_m, 1.5, 1e-5);  // tracks: centre 2 m from the box, radius 0.5
  EXPECT_NEAR(m.links[1].true_min_m, 0.8, 1e-5);  // house at swing 0: 1 m away, radius 0.2
  EXPECT_EQ(m.links[1].true_min_sample, 60u);
  EXPECT_FALSE(m.links[2].has_spheres);
  EXPECT_NEAR(m.sticky_min_true_m, 0.8, 1e-5);
  EXPECT_EQ(m.clearance_samples_checked, trace.samples.size());
  EXPECT_NEAR(m.links[1].telemetry_min_m, 5.0, 1e-12);
}

TEST(RunMetrics, SparseSamplingStillChecksTheTelemetryMinimum) {
  tools::sim::RunTrace trace = SwingTrace();
  trace.samples[60].telemetry.link_clearance_um[1] = 700'000;
  tools::sim::MetricsOptions o;
  o.clearance_every_cycles = 1000;  // only the first and last, plus the telemetry minima
  const auto m = ComputeRunMetrics(trace, BoxSite(), o);
  EXPECT_NEAR(m.links[1].telemetry_min_m, 0.7, 1e-12);
  EXPECT_EQ(m.links[1].telemetry_min_sample, 60u);
  EXPECT_NEAR(m.links[1].true_min_m, 0.8, 1e-5);
  EXPECT_LT(m.clearance_samples_checked, 5u);
  EXPECT_NEAR(m.sticky_min_telemetry_m, 0.7, 1e-12);

  tools::sim::DigMetrics d;
  d.run = m;
  d.run.k_m = 0.1;
  EXPECT_TRUE(d.StickyClearOfK());
  d.run.k_m = 1.0;
  EXPECT_FALSE(d.StickyClearOfK());
}

TEST(RunMetrics, SlipperyContactTimeOutcomesAndWork) {
  tools::sim::RunTrace trace = SwingTrace();
  for (std::size_t i = 0; i < 10; ++i) trace.samples[i].telemetry.outcome = core::FilterOutcome::kSlid;
  for (std::size_t i = 10; i < 15; ++i) trace.samples[i].telemetry.contact_spheres = 3;
  for (std::size_t i = 15; i < 18; ++i) {
    trace.samples[i].telemetry.outcome = core::FilterOutcome::kSlid;
    trace.samples[i].telemetry.contact_spheres = 2;
  }
  trace.samples[20].telemetry.outcome = core::FilterOutcome::kStuck;
  trace.samples[30].telemetry.voxel_reads = 900;
  const auto m = ComputeRunMetrics(trace, BoxSite());
  EXPECT_EQ(m.slippery_contact_cycles, 18u);
  EXPECT_NEAR(m.slippery_contact_s, 0.18, 1e-12);
  EXPECT_EQ(m.outcome_cycles.at("slid"), 13u);
  EXPECT_EQ(m.outcome_cycles.at("stuck"), 1u);
  EXPECT_EQ(m.outcome_cycles.at("free"), trace.samples.size() - 14);
  EXPECT_EQ(m.status_cycles.at("running"), trace.samples.size());
  EXPECT_EQ(m.max_voxel_reads, 900u);
  EXPECT_NEAR(m.mean_voxel_reads, 900.0 / static_cast<double>(trace.samples.size()), 1e-9);
  EXPECT_EQ(m.cycles, trace.samples.size());
  EXPECT_FALSE(m.max_teeth_penetration_m.has_value());  // no stencil
}

TEST(RunMetrics, TeethPenetrationIsSignedDistanceIntoTheStencil) {
  const tools::site::Site site = sim_test::FloorSite();
  tools::sim::RunTrace trace = sim_test::EmptyTrace();
  sim_test::AddLine(trace, {5, 0, -0.5}, {4.5, 0, -0.9}, 10, 0);
  auto m = ComputeRunMetrics(trace, site);
  ASSERT_TRUE(m.max_teeth_penetration_m.has_value());
  EXPECT_NEAR(*m.max_teeth_penetration_m, -0.1, 1e-5);  // 10 cm above the floor
  EXPECT_EQ(m.max_teeth_penetration_sample, 10u);

  sim_test::AddSample(trace, {4.5, 0, -1.2});  // 20 cm into the floor (0.5 m or more from its other faces)
  m = ComputeRunMetrics(trace, site);
  EXPECT_NEAR(*m.max_teeth_penetration_m, 0.2, 1e-5);
  EXPECT_EQ(m.max_teeth_penetration_sample, 11u);
}

TEST(DigMetrics, SummaryAndJson) {
  const tools::site::Site site = sim_test::FloorSite();
  tools::sim::RunTrace trace = sim_test::EmptyTrace();
  sim_test::AddLine(trace, {7, 0, -0.5}, {4, 0, -0.8}, 100, 0);
  SoilModel soil(site);
  soil.CutAlong(trace);
  const tools::sim::DigMetrics d = tools::sim::ComputeDigMetrics(trace, site, soil);
  EXPECT_GT(d.soil.removed_m3, 0.5);
  EXPECT_TRUE(d.BeyondWithinTolerance());
  EXPECT_EQ(d.soil.beyond_m3, 0.0);

  const std::string text = tools::sim::FormatDigSummary(d);
  EXPECT_NE(text.find("dug beyond the stencil"), std::string::npos) << text;
  EXPECT_NE(text.find("bucket"), std::string::npos) << text;
  EXPECT_NE(text.find("target removed"), std::string::npos) << text;

  const nlohmann::json j = tools::sim::DigMetricsToJson(d);
  EXPECT_EQ(j.at("scenario"), "test");
  EXPECT_NEAR(j.at("soil").at("removed_m3").get<double>(), d.soil.removed_m3, 1e-12);
  EXPECT_TRUE(j.at("soil").at("beyond_within_tolerance").get<bool>());
  EXPECT_EQ(j.at("run").at("links").size(), 5u);
  EXPECT_EQ(j.at("run").at("links")[4].at("mode"), "slippery");
  EXPECT_EQ(j.at("run").at("cycles").get<std::size_t>(), trace.samples.size());

  const auto dir = std::filesystem::temp_directory_path() / ("stickslip_metrics_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "metrics.json").string();
  tools::sim::WriteDigMetricsJson(path, d);
  const nlohmann::json back = nlohmann::json::parse(tools::ReadTextFile(path));
  EXPECT_EQ(back, j);
  std::filesystem::remove_all(dir);
}

TEST(DigMetrics, InfiniteClearancesBecomeNull) {
  tools::sim::DigMetrics d;
  d.run.links.push_back({});
  d.run.links[0].true_min_m = std::numeric_limits<double>::infinity();
  d.run.sticky_min_true_m = std::numeric_limits<double>::infinity();
  const nlohmann::json j = tools::sim::DigMetricsToJson(d);
  EXPECT_TRUE(j.at("run").at("links")[0].at("true_min_clearance_m").is_null());
  EXPECT_TRUE(j.at("run").at("sticky_min_true_clearance_m").is_null());
  EXPECT_NO_THROW((void)j.dump());
}

TEST(RunMetrics, EmptyOrNonFiniteTracesGiveClearErrors) {
  const tools::site::Site site = sim_test::FloorSite();
  tools::sim::RunTrace empty = sim_test::EmptyTrace();
  EXPECT_THROW(ComputeRunMetrics(empty, site), tools::ToolError);
  tools::sim::RunTrace bad = sim_test::EmptyTrace();
  sim_test::AddLine(bad, {7, 0, -0.5}, {6, 0, -0.9}, 4, 0);
  bad.period_s = std::numeric_limits<double>::quiet_NaN();
  try {
    (void)ComputeRunMetrics(bad, site);
    FAIL() << "expected a ToolError";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("period_s"), std::string::npos) << e.what();
  }
  tools::sim::MetricsOptions o;
  o.z_step_m = -1;
  EXPECT_THROW(ComputeSoilVolumes(SoilModel(site), site, o), tools::ToolError);
}

}  // namespace
