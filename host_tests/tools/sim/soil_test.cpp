// The soil heightfield cut by the teeth edge and the bucket body
// (tools/sim/soil.hpp; docs/simulation.md, "Soil model").
#include "tools/sim/soil.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "sim_test_support.hpp"
#include "tools/common/tool_error.hpp"

namespace {

using sim_test::Vec3;
using tools::sim::SoilGrid;
using tools::sim::SoilModel;
using tools::sim::SoilOptions;

// 18 m x 18 m around the origin, flat ground at z = 0; the origin is off the
// cell lattice so no boundary falls exactly on a cell centre.
SoilModel FlatSoil(double cell = 0.05, SoilOptions options = {}) {
  SoilGrid g;
  g.x0_m = -9.0123;
  g.y0_m = -9.0077;
  g.cell_m = cell;
  g.nx = g.ny = static_cast<std::size_t>(18.0 / cell);
  return SoilModel(
      g, [](double, double) { return 0.0; }, options);
}

TEST(SoilModel, HorizontalPassRemovesTheSweptBandToTheEdgeDepth) {
  SoilModel soil = FlatSoil();
  const double w = 1.2, depth = 0.4, len = 3.0;
  const Vec3 lat{0, 1, 0};
  // Along x from 1 to 4 at z = -0.4, in 30 steps like successive cycles.
  for (int i = 0; i < 30; ++i) {
    soil.SweepEdge({1.0 + 0.1 * i, 0, -depth}, lat, {1.0 + 0.1 * (i + 1), 0, -depth}, lat, w);
  }
  const double tau = soil.EdgeThicknessM();
  EXPECT_DOUBLE_EQ(tau, 0.05);  // default: one cell
  const double expected = (len + tau) * w * depth;
  const double cell = soil.Grid().cell_m;
  // Discretisation: at most one row of cells along each side of the band.
  EXPECT_NEAR(soil.RemovedVolumeM3(), expected, (len + tau + w) * cell * depth + 1e-9);
  EXPECT_NEAR(soil.MaxCutDepthM(), depth, 1e-12);
  // Inside the band every cell sits at the edge height; well outside, untouched.
  EXPECT_DOUBLE_EQ(*soil.ZAt(2.5, 0.0), -depth);
  EXPECT_DOUBLE_EQ(*soil.ZAt(2.5, 0.5), -depth);
  EXPECT_DOUBLE_EQ(*soil.ZAt(2.5, 0.7), 0.0);
  EXPECT_DOUBLE_EQ(*soil.ZAt(0.9, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(*soil.ZAt(4.1, 0.0), 0.0);
}

TEST(SoilModel, FinerCellsConvergeToTheContinuousVolume) {
  const double w = 1.2, depth = 0.4, len = 3.0;
  double previous_error = std::numeric_limits<double>::infinity();
  for (const double cell : {0.1, 0.05, 0.02}) {
    SoilOptions o;
    o.edge_thickness_m = 0;  // the bare segment: the band is exactly len x w
    SoilModel soil = FlatSoil(cell, o);
    soil.SweepEdge({1, 0, -depth}, {0, 1, 0}, {4, 0, -depth}, {0, 1, 0}, w);
    const double error = std::fabs(soil.RemovedVolumeM3() - len * w * depth);
    EXPECT_LE(error, (len + w) * cell * depth);
    EXPECT_LE(error, previous_error + 1e-12);
    previous_error = error;
  }
}

TEST(SoilModel, PassAboveTheGroundRemovesNothing) {
  SoilModel soil = FlatSoil();
  soil.SweepEdge({1, 0, 0.05}, {0, 1, 0}, {4, 0, 0.05}, {0, 1, 0}, 1.2);
  soil.CarveSphere({2, 0, 0.5}, 0.45);
  EXPECT_EQ(soil.RemovedVolumeM3(), 0.0);
  EXPECT_EQ(soil.CutAreaM2(), 0.0);
}

TEST(SoilModel, DescendingPassCutsToTheLowestEdgeHeightOverEachCell) {
  SoilModel soil = FlatSoil();
  // From z = 0 down to z = -1 over x in [0, 2]: the floor of the cut is the
  // edge's straight descent.
  soil.SweepEdge({0, 0, 0}, {0, 1, 0}, {2, 0, -1}, {0, 1, 0}, 1.0);
  for (const double x : {0.5, 1.0, 1.5}) {
    EXPECT_NEAR(*soil.ZAt(x, 0.0), -x / 2, 0.05 / 2 + 0.025 / 2 + 1e-9) << x;
  }
}

TEST(SoilModel, VerticalPlungeCutsAStripOneEdgeThicknessDeep) {
  SoilModel soil = FlatSoil();
  soil.SweepEdge({2, 0, 0.5}, {0, 1, 0}, {2, 0, -1}, {0, 1, 0}, 1.0);
  // Band: 1.0 m along the edge, one cell (0.05 m) across, 1 m deep.
  EXPECT_NEAR(soil.RemovedVolumeM3(), 1.0 * 0.05 * 1.0, (1.0 + 0.05) * 0.05 * 1.0);
  EXPECT_GT(soil.RemovedVolumeM3(), 0.0);
}

TEST(SoilModel, SwingSweepsAnArcBand) {
  // The edge tangential at radius 5 m, swung by 90 degrees about the origin,
  // at 1 degree per step: it slides along its own length.
  SoilModel soil = FlatSoil();
  const double r = 5, w = 1.0, depth = 0.3;
  for (int i = 0; i < 90; ++i) {
    const double a0 = i * std::numbers::pi / 180, a1 = (i + 1) * std::numbers::pi / 180;
    soil.SweepEdge({r * std::cos(a0), r * std::sin(a0), -depth}, {-std::sin(a0), std::cos(a0), 0},
                   {r * std::cos(a1), r * std::sin(a1), -depth}, {-std::sin(a1), std::cos(a1), 0}, w);
  }
  // The band: radially from r - tau/2 (the edge's centre) out to the chord's
  // ends at r + w^2 / (8 r) + tau/2, along the arc, plus the edge at each end.
  const double arc = r * std::numbers::pi / 2;
  const double tau = soil.EdgeThicknessM();
  const double expected_area = arc * (tau + w * w / (8 * r)) + w * tau;
  EXPECT_NEAR(soil.CutAreaM2(), expected_area, 0.15 * expected_area);
  EXPECT_NEAR(soil.MaxCutDepthM(), depth, 1e-12);
  EXPECT_DOUBLE_EQ(*soil.ZAt(0.9 * r * std::cos(0.7), 0.9 * r * std::sin(0.7)), 0.0);
}

TEST(SoilModel, LargeRotationInOneStepIsSplitIntoSubSteps) {
  // The edge rotating 90 degrees about its own centre sweeps a disc of its
  // half-width: that only works if the rotation is subdivided.
  SoilModel soil = FlatSoil(0.02);
  soil.SweepEdge({0, 0, -0.2}, {1, 0, 0}, {0, 0, -0.2}, {std::cos(1.5707), std::sin(1.5707), 0}, 2.0);
  const double quarter_discs = 2 * (std::numbers::pi / 4);  // two opposite quarter discs of radius 1
  EXPECT_NEAR(soil.CutAreaM2(), quarter_discs, 0.1 * quarter_discs);
}

TEST(SoilModel, SphereCarvesItsLowerHemisphere) {
  SoilModel soil = FlatSoil(0.02);
  const double r = 0.5;
  soil.CarveSphere({1, 1, 0}, r);
  const double hemisphere = 2.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(soil.RemovedVolumeM3(), hemisphere, 0.02 * hemisphere);
  EXPECT_NEAR(*soil.ZAt(1.01, 1.01), -std::sqrt(r * r - 0.0002), 0.02);
}

TEST(SoilModel, BucketEdgeWidthIsTheTeethLineInsideTheSpheres) {
  const double w = tools::sim::BucketEdgeWidthM(sim_test::BucketSpheres(), 1'500'000);
  EXPECT_NEAR(w, 2 * sim_test::BucketHalfWidth(), 1e-5);
  // No sphere reaches the teeth line: a clear error, not a zero width.
  EXPECT_THROW(tools::sim::BucketEdgeWidthM({sim_test::Sphere(0.5, 0, 0, 0.3)}, 1'500'000), tools::ToolError);
}

TEST(SoilModel, CutAlongATraceFollowsTheTeeth) {
  // A straight pull at z = -1 from x = 7 to 4 (the bucket pointing down).
  tools::sim::RunTrace trace = sim_test::EmptyTrace();
  sim_test::AddLine(trace, {7, 0, -1}, {4, 0, -1}, 300, 0);
  SoilOptions o;
  o.cut_with_bucket_body = false;
  SoilModel soil = FlatSoil(0.05, o);
  soil.CutAlong(trace);
  const double w = 2 * sim_test::BucketHalfWidth();
  EXPECT_NEAR(soil.EdgeWidthM(), w, 1e-5);
  const double expected = (3.0 + 0.05) * w * 1.0;
  EXPECT_NEAR(soil.RemovedVolumeM3(), expected, (3.05 + w) * 0.05 + 1e-3);
  EXPECT_NEAR(*soil.ZAt(5.5, 0.0), -1.0, 1e-5);
  EXPECT_DOUBLE_EQ(*soil.ZAt(5.5, w / 2 + 0.1), 0.0);

  // With the bucket body the spheres (which reach 0.1 m below the teeth)
  // carve more, never less.
  SoilModel body = FlatSoil(0.05);
  body.CutAlong(trace);
  EXPECT_GT(body.RemovedVolumeM3(), soil.RemovedVolumeM3());
  EXPECT_NEAR(*body.ZAt(5.5, 0.15), -1.1, 0.01);  // under a sphere's centre line
}

TEST(SoilModel, CutAlongAboveTheGroundRemovesNothing) {
  tools::sim::RunTrace trace = sim_test::EmptyTrace();
  sim_test::AddLine(trace, {7, 0, 0.4}, {4, 0, 0.4}, 100, 0);
  SoilModel soil = FlatSoil();
  soil.CutAlong(trace);
  EXPECT_EQ(soil.RemovedVolumeM3(), 0.0);
}

TEST(SoilModel, SiteConstructorCoversTheMappedBox) {
  const tools::site::Site site = sim_test::FloorSite();
  const SoilModel soil(site);
  EXPECT_EQ(soil.Grid().nx, 280u);  // 14 m / 5 cm
  EXPECT_EQ(soil.Grid().ny, 240u);
  EXPECT_DOUBLE_EQ(*soil.InitialZAt(3, 3), 0.0);
  EXPECT_FALSE(soil.InitialZAt(20, 0).has_value());
}

TEST(SoilModel, BadInputGivesClearErrors) {
  tools::site::Site site = sim_test::FloorSite();
  SoilOptions bad;
  bad.cell_m = 0;
  EXPECT_THROW(SoilModel(site, bad), tools::ToolError);
  bad.cell_m = 1e-4;  // 140000 x 120000 cells
  try {
    SoilModel s(site, bad);
    FAIL() << "expected a ToolError";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("floor_test_site.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exceed"), std::string::npos) << e.what();
  }

  SoilModel soil = FlatSoil();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(soil.SweepEdge({nan, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, 1), tools::ToolError);
  EXPECT_THROW(soil.CarveSphere({0, 0, 0}, nan), tools::ToolError);

  tools::sim::RunTrace empty = sim_test::EmptyTrace();
  try {
    soil.CutAlong(empty);
    FAIL() << "expected a ToolError";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("no samples"), std::string::npos) << e.what();
  }

  tools::sim::RunTrace broken = sim_test::EmptyTrace();
  sim_test::AddLine(broken, {7, 0, -1}, {4, 0, -1}, 10, 0);
  broken.samples[5].teeth_m.z = nan;
  try {
    soil.CutAlong(broken);
    FAIL() << "expected a ToolError";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("samples[5]"), std::string::npos) << e.what();
  }

  tools::sim::RunTrace no_bucket = sim_test::EmptyTrace();
  sim_test::AddLine(no_bucket, {7, 0, -1}, {4, 0, -1}, 10, 0);
  no_bucket.link_spheres.resize(3);
  EXPECT_THROW(soil.CutAlong(no_bucket), tools::ToolError);

  EXPECT_THROW(SoilModel(SoilGrid{0, 0, 0.05, 10, 10}, [](double, double) { return std::nan(""); }), tools::ToolError);
}

}  // namespace
