// The generator's fine bricks (tools/site/fine_bricks.cpp): the clearance
// the core reads from a generated map with bricks never exceeds the exact
// distance to the obstacle, computed here analytically (a box), at random
// points, on brick borders and just outside the bricks' coverage; inside the
// band it is within ρ_f√3 + δ_f of exact; the keys are checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/clearance/clearance.hpp"
#include "core/map/voxel_map.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/site.hpp"

namespace {

using tools::site::GenerateSiteMap;
using tools::site::MapOptions;
using tools::site::ParseSite;

// A box of 1.2 x 0.9 x 0.7 m centred at (0.31, -0.17, 0.05), rotated by nothing.
constexpr double kLo[3] = {0.31 - 0.6, -0.17 - 0.45, 0.05 - 0.35};
constexpr double kHi[3] = {0.31 + 0.6, -0.17 + 0.45, 0.05 + 0.35};

double BoxDistanceM(double x, double y, double z) {
  const double p[3] = {x, y, z};
  double sq = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({kLo[a] - p[a], 0.0, p[a] - kHi[a]});
    sq += d * d;
  }
  return std::sqrt(sq);
}

std::string SiteJson(const std::string& grid_extra, const std::string& obstacle_extra) {
  return std::string(R"({"format": "stickslip-site/1", "name": "b", "grid": {"origin": [-2.013, -1.987, -1.504], )") +
         R"("extent": [4.5, 4.2, 3.3], "voxel": 0.15, "code_step": 0.016)" + grid_extra + "}, " +
         R"("machine": {"position": [0, 0, 0]}, "obstacles": [{"type": "box", "position": [0.31, -0.17, 0.05], )" +
         R"("size": [1.2, 0.9, 0.7])" + obstacle_extra + "}]}";
}

struct Generated {
  tools::site::SiteMap map;
  core::VoxelMapView view;
};

Generated Generate(const std::string& json) {
  const tools::site::Site site = ParseSite(json, "bricks.json", ".");
  Generated g{GenerateSiteMap(site, MapOptions{}), {}};
  const auto coarse = core::VoxelMapView::Create(g.map.geometry, g.map.codes.data(), g.map.codes.size());
  EXPECT_TRUE(coarse.ok());
  const tools::BrickData& b = g.map.bricks;
  core::BrickGrid grid;
  if (b.BrickCount() != 0) {
    grid.subdivision = b.subdivision;
    grid.fine_voxel_um = g.map.geometry.voxel_um / static_cast<std::int32_t>(b.subdivision);
    grid.fine_code_step_um = b.fine_code_step_um;
    grid.band_max_code = b.band_max_code;
    grid.brick_count = b.BrickCount();
    grid.table_count = b.TableCount();
    grid.directory_count = static_cast<std::uint32_t>(b.directory.size());
    grid.directory = b.directory.data();
    grid.tables = b.tables.data();
    grid.codes = b.codes.data();
  }
  const auto with = coarse.value().WithBricks(grid);
  EXPECT_TRUE(with.ok()) << core::StatusName(with.status());
  g.view = with.value();
  return g;
}

double PointM(const core::VoxelMapView& map, double x, double y, double z) {
  core::WorkCounter work;
  const core::Vec3Um p{static_cast<std::int32_t>(std::lround(x * 1e6)), static_cast<std::int32_t>(std::lround(y * 1e6)),
                       static_cast<std::int32_t>(std::lround(z * 1e6))};
  return core::PointClearanceUm(map, p, work) * 1e-6;
}

TEST(FineBricks, GeneratedBricksAreConservativeAndTightInTheBand) {
  const Generated g = Generate(SiteJson("", R"(, "fine_band_m": 0.3)"));
  ASSERT_GT(g.map.bricks.BrickCount(), 500u);
  EXPECT_EQ(g.map.bricks.subdivision, 6u);  // 2.5 cm by default in 15 cm voxels
  EXPECT_LE(g.map.fine_worst_slack_m, 0.002 + 1e-6);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-2.0, 2.45), y(-1.98, 2.2), z(-1.5, 1.79);
  int in_band = 0;
  for (int n = 0; n < 100000; ++n) {
    const double px = x(rng), py = y(rng), pz = z(rng);
    const double exact = BoxDistanceM(px, py, pz);
    const double got = PointM(g.view, px, py, pz);
    ASSERT_LE(got, exact + 1e-6) << px << "," << py << "," << pz;
    if (exact > 0.01 && exact < 0.3) {
      ++in_band;
      // Every point within the band is covered: ρ_f√3 + δ_f + rounding.
      ASSERT_GE(got, exact - (0.025 * std::sqrt(3.0) + 0.002 + 2e-6)) << px << "," << py << "," << pz;
    }
  }
  EXPECT_GT(in_band, 1000);
}

TEST(FineBricks, BrickBordersAndTheEdgeOfTheCoverageStayConservative) {
  const Generated g = Generate(SiteJson("", R"(, "fine_band_m": 0.1)"));
  ASSERT_GT(g.map.bricks.BrickCount(), 0u);
  // A line of points along x across the box's +y face at every distance
  // through and beyond the band, stepping 1 mm: brick borders every 2.5 cm,
  // coarse borders every 15 cm, the coverage's edge somewhere past 10 cm.
  bool saw_fine = false, saw_coarse_only = false;
  for (double d = 0.0005; d < 0.6; d += 0.0131) {
    for (double px = -0.5; px < 1.1; px += 0.001) {
      const double py = kHi[1] + d, pz = 0.123;
      const double exact = BoxDistanceM(px, py, pz);
      const double got = PointM(g.view, px, py, pz);
      ASSERT_LE(got, exact + 1e-6) << px << "," << py;
      core::VoxelIndex v{};
      ASSERT_TRUE(g.view.Locate(
          {static_cast<std::int32_t>(std::lround(px * 1e6)), static_cast<std::int32_t>(std::lround(py * 1e6)), 123000},
          v));
      (g.view.BrickOf(v.i, v.j, v.k) == core::kNoBrick ? saw_coarse_only : saw_fine) = true;
    }
  }
  EXPECT_TRUE(saw_fine);
  EXPECT_TRUE(saw_coarse_only);
}

TEST(FineBricks, KeysDecideWhereBricksGo) {
  // A box asks for none by default; fine_voxel 0 turns them off.
  EXPECT_EQ(Generate(SiteJson("", "")).map.bricks.BrickCount(), 0u);
  EXPECT_EQ(Generate(SiteJson(R"(, "fine_voxel": 0)", R"(, "fine_band_m": 0.3)")).map.bricks.BrickCount(), 0u);
  // 5 cm: n = 3.
  EXPECT_EQ(Generate(SiteJson(R"(, "fine_voxel": 0.05)", R"(, "fine_band_m": 0.2)")).map.bricks.subdivision, 3u);
  // 4 cm does not divide 15 cm.
  try {
    (void)Generate(SiteJson(R"(, "fine_voxel": 0.04)", R"(, "fine_band_m": 0.2)"));
    FAIL() << "a fine voxel that does not divide the voxel was accepted";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.fine_voxel"), std::string::npos) << e.what();
  }
  try {
    (void)ParseSite(SiteJson("", R"(, "fine_band_m": -1)"), "bricks.json", ".");
    FAIL() << "a negative band was accepted";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("fine_band_m"), std::string::npos) << e.what();
  }
}

}  // namespace
