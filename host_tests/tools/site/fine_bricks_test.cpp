// The generator's fine bricks (tools/site/fine_bricks.cpp): the clearance
// the core reads from a generated map with bricks never exceeds the exact
// distance to the obstacle, computed here analytically (a box), at random
// points, on brick borders and just outside the bricks' coverage; inside the
// band it is within ρ_f√3 + δ_f of exact; the keys are checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/clearance/clearance.hpp"
#include "core/map/voxel_map.hpp"
#include "site_test_support.hpp"
#include "tools/common/mesh_stl_io.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/geometry.hpp"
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

// The exact distance between the box lo..hi and the cube centred at p with
// half edge `half`, both axis-aligned.
double CubeToAabbM(const double p[3], double half, const double lo[3], const double hi[3]) {
  double sq = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({lo[a] - (p[a] + half), 0.0, (p[a] - half) - hi[a]});
    sq += d * d;
  }
  return std::sqrt(sq);
}

double CubeToBoxM(double x, double y, double z, double half) {
  const double p[3] = {x, y, z};
  return CubeToAabbM(p, half, kLo, kHi);
}

// What a fine code of step step_um stores for a fine voxel whose cube lies
// m from the solids (fine_bricks.hpp): m plus the half-diagonal the core
// subtracts, 0 where its centre is inside a solid (m < 0).
std::uint8_t FineCodeFor(double m, std::int32_t fine_voxel_um, std::int32_t step_um) {
  if (m < 0) return 0;
  const double stored_um = m * 1e6 + core::HalfDiagonalUm(fine_voxel_um);
  const double q = std::floor((stored_um - 1) / step_um);
  return static_cast<std::uint8_t>(std::clamp(q, 0.0, 255.0));
}

std::string SiteJson(const std::string& grid_extra, const std::string& obstacle_extra) {
  return std::string(R"({"format": "stickslip-site/1", "name": "b", "grid": {"origin": [-2.013, -1.987, -1.504], )") +
         R"("extent": [4.5, 4.2, 3.3], "voxel": 0.15, "code_step": 0.016)" + grid_extra + "}, " +
         R"("machine": {"position": [0, 0, 0]}, "obstacles": [{"type": "box", "position": [0.31, -0.17, 0.05], )" +
         R"("size": [1.2, 0.9, 0.7])" + obstacle_extra + "}]}";
}

struct Generated {
  tools::site::SiteMap map;
  tools::BrickDirectoryBox box;  // the directory as the image stores it
  core::VoxelMapView view;
};

Generated GenerateFor(const tools::site::Site& site) {
  Generated g{GenerateSiteMap(site, MapOptions{}), {}, {}};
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
    g.box = b.Box(g.map.geometry.nx, g.map.geometry.ny, g.map.geometry.nz);
    for (int a = 0; a < 3; ++a) {
      grid.box_first[a] = g.box.first[a];
      grid.box_count[a] = g.box.count[a];
    }
    grid.directory_count = static_cast<std::uint32_t>(g.box.entries.size());
    grid.directory = g.box.entries.data();
    grid.tables = b.tables.data();
    grid.codes = b.codes.data();
  }
  const auto with = coarse.value().WithBricks(grid);
  EXPECT_TRUE(with.ok()) << core::StatusName(with.status());
  g.view = with.value();
  return g;
}

Generated Generate(const std::string& json) { return GenerateFor(ParseSite(json, "bricks.json", ".")); }

double PointM(const core::VoxelMapView& map, double x, double y, double z) {
  core::WorkCounter work;
  const core::Vec3Um p{static_cast<std::int32_t>(std::lround(x * 1e6)), static_cast<std::int32_t>(std::lround(y * 1e6)),
                       static_cast<std::int32_t>(std::lround(z * 1e6))};
  return core::PointClearanceUm(map, p, work) * 1e-6;
}

TEST(FineBricks, GeneratedBricksAreConservativeAndTightInTheBand) {
  const Generated g = Generate(SiteJson("", R"(, "fine_band_m": 0.3)"));
  ASSERT_GT(g.map.brick_voxels, 500u);
  EXPECT_EQ(g.map.bricks.subdivision, 6u);  // 2.5 cm by default in 15 cm voxels
  EXPECT_LE(g.map.fine_worst_slack_m, 0.002 + 1e-6);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-2.0, 2.45), y(-1.98, 2.2), z(-1.5, 1.79);
  int in_band = 0, facing = 0;
  for (int n = 0; n < 100000; ++n) {
    const double px = x(rng), py = y(rng), pz = z(rng);
    const double exact = BoxDistanceM(px, py, pz);
    const double got = PointM(g.view, px, py, pz);
    ASSERT_LE(got, exact + 1e-6) << px << "," << py << "," << pz;
    if (exact > 0.01 && exact < 0.3) {
      ++in_band;
      // Every point within the band is covered: ρ_f√3 + δ_f + rounding.
      ASSERT_GE(got, exact - (0.025 * std::sqrt(3.0) + 0.002 + 2e-6)) << px << "," << py << "," << pz;
      // Facing an axis-aligned face (a fine voxel's width from its edges),
      // the code holds the cube's gap to the face: within ρ_f + δ_f, where a
      // code of the centre's distance alone was up to ρ_f√3 + δ_f below.
      const double pq[3] = {px, py, pz};
      int outside = 0;
      bool near_edge = false;
      for (int a = 0; a < 3; ++a) {
        outside += pq[a] < kLo[a] || pq[a] > kHi[a];
        near_edge = near_edge || (pq[a] > kLo[a] - 0.03 && pq[a] < kLo[a] + 0.03) ||
                    (pq[a] > kHi[a] - 0.03 && pq[a] < kHi[a] + 0.03);
      }
      if (outside == 1 && !near_edge && exact > 0.03) {  // the fine voxel clear of the face
        ++facing;
        ASSERT_GE(got, exact - (0.025 + 0.002 + 3e-6)) << px << "," << py << "," << pz;
      }
    }
  }
  EXPECT_GT(in_band, 1000);
  EXPECT_GT(facing, 500);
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

// Soil is no obstacle, so the bucket can pass a dig volume's open ends: the
// soil beyond a trench's start and end, underground and outside the dig
// volume, has bricks like the trench itself, and only the walls' solid
// voxels have none. A voxel there without a brick would read the coarse
// bound, 11 cm below its neighbour's fine one, and freeze the slide.
TEST(FineBricks, TheSoilBeyondAnOpenEndOfTheDigVolumeHasBricks) {
  const Generated g = Generate(
      R"({"format": "stickslip-site/1", "name": "ends", "grid": {"origin": [-1, -2.5, -2.5], "extent": [5, 5, 3], )"
      R"("voxel": 0.15, "code_step": 0.016}, "machine": {"position": [0, 0, 0]}, "soil": {"surface_z": 0}, )"
      R"("obstacles": [{"type": "trench", "name": "t", "position": [1, 0, 0], "heading_deg": 0, "length": 2, )"
      R"("width": 1.5, "depth": 1, "height": 0, "thickness": 0.45}]})");
  ASSERT_GT(g.map.brick_voxels, 0u);
  auto has_brick = [&](double x, double y, double z) {
    core::VoxelIndex v{};
    EXPECT_TRUE(
        g.view.Locate({static_cast<std::int32_t>(std::lround(x * 1e6)), static_cast<std::int32_t>(std::lround(y * 1e6)),
                       static_cast<std::int32_t>(std::lround(z * 1e6))},
                      v));
    return g.view.BrickOf(v.i, v.j, v.k) != core::kNoBrick;
  };
  // 0.2 m above the trench's floor (at -1 m), mid-width: in the trench, and
  // in the soil 0.1, 0.3 and 0.5 m before its start (x = 1 m) and past its end (x = 3 m).
  EXPECT_TRUE(has_brick(2.0, 0.0, -0.8));
  for (const double x : {0.9, 0.7, 0.5, 3.1, 3.3}) EXPECT_TRUE(has_brick(x, 0.0, -0.8)) << "x " << x;
  // Inside the side wall (y from 0.75 to 1.2 m): solid, no brick.
  EXPECT_FALSE(has_brick(2.0, 1.0, -0.8));
}

TEST(FineBricks, IdenticalBricksAreStoredOnceAndEveryVoxelReadsItsOwn) {
  // The box's faces are planes: voxels at the same depth along a face have
  // identical bricks, which the section stores once.
  const Generated g = Generate(SiteJson("", R"(, "fine_band_m": 0.3)"));
  const tools::BrickData& b = g.map.bricks;
  ASSERT_GT(g.map.brick_voxels, 500u);
  EXPECT_LT(b.BrickCount() * 3, g.map.brick_voxels) << "a box's bricks should mostly repeat";
  const std::size_t per = std::size_t{b.subdivision} * b.subdivision * b.subdivision;
  std::set<std::string> distinct;
  for (std::uint32_t n = 0; n < b.BrickCount(); ++n) {
    distinct.emplace(b.codes.begin() + static_cast<std::ptrdiff_t>(n * per),
                     b.codes.begin() + static_cast<std::ptrdiff_t>((n + 1) * per));
  }
  EXPECT_EQ(distinct.size(), b.BrickCount()) << "two stored bricks have the same codes";
  std::set<std::vector<std::uint16_t>> tables;
  for (std::uint32_t t = 0; t < b.TableCount(); ++t) {
    tables.emplace(b.tables.begin() + static_cast<std::ptrdiff_t>(t * 64),
                   b.tables.begin() + static_cast<std::ptrdiff_t>((t + 1) * 64));
  }
  EXPECT_EQ(tables.size(), b.TableCount()) << "two stored tables have the same entries";
  // Every voxel with a brick names one whose codes are those of its own
  // fine voxels, against the exact distance from each fine voxel's cube to
  // the box.
  const core::VoxelGridGeometry& geo = g.map.geometry;
  const std::int64_t rf = geo.voxel_um / static_cast<std::int32_t>(b.subdivision);
  std::size_t voxels = 0;
  for (std::uint32_t k = 0; k < geo.nz; ++k) {
    for (std::uint32_t j = 0; j < geo.ny; ++j) {
      for (std::uint32_t i = 0; i < geo.nx; ++i) {
        const std::uint16_t brick = g.view.BrickOf(i, j, k);
        if (brick == core::kNoBrick) continue;
        ++voxels;
        const std::uint8_t* codes = b.codes.data() + std::size_t{brick} * per;
        for (std::uint32_t f = 0; f < per; ++f) {
          const std::uint32_t fi = f % b.subdivision, fj = f / b.subdivision % b.subdivision,
                              fk = f / (b.subdivision * b.subdivision);
          const double x =
              static_cast<double>(geo.origin_um.x + std::int64_t{i} * geo.voxel_um + fi * rf + rf / 2) * 1e-6;
          const double y =
              static_cast<double>(geo.origin_um.y + std::int64_t{j} * geo.voxel_um + fj * rf + rf / 2) * 1e-6;
          const double z =
              static_cast<double>(geo.origin_um.z + std::int64_t{k} * geo.voxel_um + fk * rf + rf / 2) * 1e-6;
          const double gap = CubeToBoxM(x, y, z, static_cast<double>((rf + 1) / 2) * 1e-6);
          const bool inside = BoxDistanceM(x, y, z) <= 0;
          ASSERT_EQ(codes[f], FineCodeFor(inside ? -1 : gap, static_cast<std::int32_t>(rf), b.fine_code_step_um))
              << "voxel " << i << "," << j << "," << k << " fine " << f;
          // The core's bound never exceeds the gap, and is within δ_f of it.
          const double bound =
              (codes[f] * b.fine_code_step_um - core::HalfDiagonalUm(static_cast<std::int32_t>(rf))) * 1e-6;
          ASSERT_LE(bound, gap - 1e-6 + 1e-9) << "voxel " << i << "," << j << "," << k << " fine " << f;
          if (!inside && gap < 0.48) {  // below the codes' saturation, 255 δ_f = 0.51 m
            ASSERT_GT(bound, gap - 0.002 - 2e-6) << "voxel " << i << "," << j << "," << k << " fine " << f;
          }
        }
      }
    }
  }
  EXPECT_EQ(voxels, g.map.brick_voxels);
}

TEST(FineBricks, ABrickThatNeverBeatsTheCoarseBoundIsLeftOut) {
  // A 0.9 m band: past the fine codes' saturation (255 δ_f = 0.51 m) the
  // coarse bound wins at every fine centre, and those voxels get no brick.
  const Generated g = Generate(SiteJson("", R"(, "fine_band_m": 0.9)"));
  const core::VoxelGridGeometry& geo = g.map.geometry;
  const double hd = std::sqrt(3.0) * 0.5 * geo.voxel_um * 1e-6, fine_hd = hd / 6;
  const std::int64_t rf = geo.voxel_um / 6;
  std::size_t left_out = 0, kept = 0;
  for (std::uint32_t k = 0; k < geo.nz; ++k) {
    for (std::uint32_t j = 0; j < geo.ny; ++j) {
      for (std::uint32_t i = 0; i < geo.nx; ++i) {
        const tools::Vec3 c = tools::site::VoxelCentre(geo, i, j, k);
        const double centre = BoxDistanceM(c.x, c.y, c.z);
        if (centre <= 0.0 || centre > 0.9) continue;  // inside the box, or beyond the band
        if (g.view.BrickOf(i, j, k) != core::kNoBrick) {
          ++kept;
          continue;
        }
        ++left_out;
        // What a brick would have given at each fine voxel, from the exact
        // gap of its cube: never above the coarse bound, so leaving it out
        // changes no value.
        const double coarse = g.map.codes[(std::size_t{k} * geo.ny + j) * geo.nx + i] * 0.016 - hd;
        for (std::int64_t f = 0; f < 216; ++f) {
          const double x =
              static_cast<double>(geo.origin_um.x + std::int64_t{i} * geo.voxel_um + (f % 6) * rf + rf / 2) * 1e-6;
          const double y =
              static_cast<double>(geo.origin_um.y + std::int64_t{j} * geo.voxel_um + (f / 6 % 6) * rf + rf / 2) * 1e-6;
          const double z =
              static_cast<double>(geo.origin_um.z + std::int64_t{k} * geo.voxel_um + (f / 36) * rf + rf / 2) * 1e-6;
          const double gap = CubeToBoxM(x, y, z, static_cast<double>((rf + 1) / 2) * 1e-6);
          const double code = FineCodeFor(BoxDistanceM(x, y, z) <= 0 ? -1 : gap, static_cast<std::int32_t>(rf), 2000);
          ASSERT_LE(code * 0.002 - fine_hd, coarse + 2e-6) << "voxel " << i << "," << j << "," << k << " fine " << f;
        }
      }
    }
  }
  EXPECT_GT(kept, 500u);
  EXPECT_GT(left_out, 100u) << "the band's outer voxels should have been left out";
  EXPECT_LE(g.view.bricks().band_max_code * 0.016, 0.51 + hd + 0.016) << "the band ends where the bricks stop paying";
}

// A trench stencil (default band) with a meshed block floating 15 cm above
// its floor, a pole 8 cm above one wall's top and a heightfield (its own
// band, all below the soil) just before its open end: near every surface
// another one lies just beyond it, so the nearest obstacle changes within
// bricks. δ_f = 1 mm saturates the fine codes at 0.255 m, inside the band.
std::string MixedSiteJson() {
  return R"({"format": "stickslip-site/1", "name": "mixed", "grid": {"origin": [-0.953, -1.047, -1.102],
    "extent": [2.6, 2.1, 1.6], "voxel": 0.1, "code_step": 0.016, "fine_code_step": 0.001, "fine_band": 0.2},
    "machine": {"position": [0, 0, 0]}, "soil": {"surface_z": 0}, "obstacles": [
    {"type": "trench", "position": [0, 0, 0], "length": 1.2, "width": 1.0, "depth": 0.6, "thickness": 0.25},
    {"type": "mesh", "file": "block.stl"},
    {"type": "cylinder", "position": [0.6, 0.62, 0.12], "rpy_deg": [0, 90, 0], "radius": 0.04, "length": 0.9},
    {"type": "heightfield", "file": "patch.asc", "bottom_z": -1.0, "fine_band_m": 0.12}]})";
}

void WriteMixedSiteFiles(const site_test::TempDir& dir) {
  tools::mesh::Mesh block = site_test::BoxMesh({0.5, -0.15, -0.45}, {0.8, 0.15, -0.3}, site_test::RefPose{});
  dir.WriteBytes("block.stl", tools::mesh::BinaryStl(block));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> h(-0.5, -0.25);
  std::string text = "ncols 5\nnrows 7\nxllcorner -0.95\nyllcorner -0.7\ncellsize 0.2\nNODATA_value -9999\n";
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 5; ++c) text += std::to_string(h(rng)) + (c < 4 ? " " : "\n");
  }
  dir.Write("patch.asc", text);
}

// The trench of MixedSiteJson as the three slabs behind its floor and walls
// (obstacles.hpp: TrenchParams), in the world frame.
constexpr double kTrenchSlabs[3][2][3] = {
    {{0, -0.75, -0.85}, {1.2, 0.75, -0.6}},  // below the floor
    {{0, 0.5, -0.85}, {1.2, 0.75, 0}},       // behind the left wall
    {{0, -0.75, -0.85}, {1.2, -0.5, 0}},     // behind the right wall
};

// The pole of MixedSiteJson, in the world frame: its axis along x through
// (0.6, 0.62, 0.12), 0.9 m long, radius 0.04 m. The gap of the cube across
// the plane normal to the cube's centre minus its nearest point of the pole.
double PoleGapM(const double c[3], double half) {
  const double ax = std::max(std::fabs(c[0] - 0.6) - 0.45, 0.0) * (c[0] < 0.6 ? -1 : 1);
  const double dy = c[1] - 0.62, dz = c[2] - 0.12, rho = std::hypot(dy, dz);
  const double out = std::max(rho - 0.04, 0.0);
  const double oy = rho > 0 ? dy / rho * out : 0, oz = rho > 0 ? dz / rho * out : 0;
  const double d = std::sqrt(ax * ax + oy * oy + oz * oz);
  return d - half * (std::fabs(ax) + std::fabs(oy) + std::fabs(oz)) / d;
}

// A lower bound on the distance from the fine voxel's cube (centre p, half
// edge `half`) to the solids, as fine_bricks.hpp promises it: the exact gap
// to the trench's slabs, the pole's gap across its supporting plane, the
// least of the per-triangle bounds over every triangle of the block and the
// terrain (by brute force, where the generator walks a BVH), and for the
// kinds without a gap of their own the distance at the centre less √3 half;
// -1 when the centre is inside one.
double PlainCubeGapM(const tools::site::Site& site, const tools::Vec3& p, double half) {
  if (site.Distance(p) <= 0) return -1;
  double best = std::numeric_limits<double>::infinity();
  const double c[3] = {p.x, p.y, p.z};
  for (const auto& o : site.obstacles) {
    if (o->Kind() == tools::site::ObstacleKind::kTrench) {
      for (const auto& slab : kTrenchSlabs) best = std::min(best, CubeToAabbM(c, half, slab[0], slab[1]));
    } else if (o->Kind() == tools::site::ObstacleKind::kCylinder) {
      best = std::min(best, PoleGapM(c, half));
    } else if ((o->Kind() == tools::site::ObstacleKind::kMesh ||
                o->Kind() == tools::site::ObstacleKind::kHeightfield) &&
               o->Distance(p) - std::sqrt(3.0) * half < 0.3) {  // beyond, both saturate the 1 mm codes
      for (const auto& t : o->Triangulate()) best = std::min(best, tools::site::geo::CubeTriangleGapBelow(p, half, t));
    } else {
      best = std::min(best, o->Distance(p) - std::sqrt(3.0) * half);
    }
  }
  return std::max(best, 0.0);
}

// What fine_bricks.hpp promises, computed the plain way: one code per fine
// voxel (PlainCubeGapM) of every coarse voxel within band + ρ√3/2 of an
// obstacle that asks for a band.
struct PlainBrick {
  bool candidate = false, kept = false;
  std::vector<std::uint8_t> codes;
  double worst_slack_m = 0;
  bool nearest_changes = false;  // not the same nearest obstacle at every fine centre outside the solids
};

PlainBrick PlainBrickAt(const tools::site::Site& site, const core::VoxelGridGeometry& g, std::uint32_t i,
                        std::uint32_t j, std::uint32_t k) {
  PlainBrick b;
  const double hd = std::sqrt(3.0) * 0.5 * g.voxel_um * 1e-6 + 1e-6;
  const tools::Vec3 c = tools::site::VoxelCentre(g, i, j, k);
  for (const auto& o : site.obstacles) {
    const double band = o->fine_band_m() >= 0 ? o->fine_band_m() : (o->IsStencil() ? site.grid.fine_band_m : 0);
    if (band <= 0 || o->Distance(c) > band + hd) continue;
    b.candidate = true;
  }
  if (!b.candidate) return b;
  const std::int64_t n = 4, rf = g.voxel_um / n, step_um = 1000;
  const std::int64_t x0 = g.origin_um.x + std::int64_t{i} * g.voxel_um + rf / 2;
  const std::int64_t y0 = g.origin_um.y + std::int64_t{j} * g.voxel_um + rf / 2;
  const std::int64_t z0 = g.origin_um.z + std::int64_t{k} * g.voxel_um + rf / 2;
  bool solid = true;
  std::size_t first_nearest = site.obstacles.size();
  for (std::int64_t fk = 0; fk < n; ++fk) {
    for (std::int64_t fj = 0; fj < n; ++fj) {
      for (std::int64_t fi = 0; fi < n; ++fi) {
        const tools::Vec3 p{static_cast<double>(x0 + fi * rf) * 1e-6, static_cast<double>(y0 + fj * rf) * 1e-6,
                            static_cast<double>(z0 + fk * rf) * 1e-6};
        const double gap = PlainCubeGapM(site, p, static_cast<double>((rf + 1) / 2) * 1e-6);
        const std::uint8_t code = FineCodeFor(gap, static_cast<std::int32_t>(rf), static_cast<std::int32_t>(step_um));
        b.codes.push_back(code);
        solid = solid && code == 0;
        const double stored = gap >= 0 ? gap + core::HalfDiagonalUm(static_cast<std::int32_t>(rf)) * 1e-6 : 0;
        b.worst_slack_m = std::max(b.worst_slack_m, std::min(stored, 255.0 * step_um * 1e-6) - code * step_um * 1e-6);
        if (code == 0) continue;
        std::size_t nearest = 0;
        for (std::size_t o = 1; o < site.obstacles.size(); ++o) {
          if (site.obstacles[o]->Distance(p) < site.obstacles[nearest]->Distance(p)) nearest = o;
        }
        if (first_nearest == site.obstacles.size()) first_nearest = nearest;
        b.nearest_changes = b.nearest_changes || nearest != first_nearest;
      }
    }
  }
  b.kept = !solid;  // soil is no obstacle: every brick outside the solids
  return b;
}

// How far the brick's best fine bound lies above its voxel's coarse bound,
// in metres: the generator keeps no brick whose margin is not positive (it
// would change no value).
double MarginOverTheCoarseBoundM(const PlainBrick& b, const tools::site::SiteMap& map, std::uint32_t i, std::uint32_t j,
                                 std::uint32_t k) {
  const core::VoxelGridGeometry& g = map.geometry;
  const std::uint8_t coarse = map.codes[(std::size_t{k} * g.ny + j) * g.nx + i];
  const std::uint8_t best = *std::max_element(b.codes.begin(), b.codes.end());
  const double fine_m = best * 1e-3 - std::sqrt(3.0) * 0.5 * (g.voxel_um / 4) * 1e-6;
  const double coarse_m = coarse * g.code_step_um * 1e-6 - std::sqrt(3.0) * 0.5 * g.voxel_um * 1e-6;
  return fine_m - coarse_m;
}

TEST(FineBricks, CodesAreThoseOfOneExactGapPerFineVoxel) {
  const site_test::TempDir dir;
  WriteMixedSiteFiles(dir);
  const tools::site::Site site = ParseSite(MixedSiteJson(), dir.dir() + "/mixed.json", dir.dir());
  const Generated gen = GenerateFor(site);
  const core::VoxelGridGeometry& g = gen.map.geometry;
  ASSERT_EQ(gen.map.bricks.subdivision, 4u);
  std::size_t candidates = 0, kept = 0, dropped_solid = 0, dropped_other = 0, closed = 0;
  std::size_t switching = 0, saturated = 0, near_cap = 0;
  double worst_slack = 0;
  for (std::uint32_t k = 0; k < g.nz; ++k) {
    for (std::uint32_t j = 0; j < g.ny; ++j) {
      for (std::uint32_t i = 0; i < g.nx; ++i) {
        const PlainBrick want = PlainBrickAt(site, g, i, j, k);
        const std::uint16_t got = gen.view.BrickOf(i, j, k);
        if (want.kept) {
          // The core's half-diagonals are rounded up to the µm: within 2 µm
          // either way is right.
          const double margin = MarginOverTheCoarseBoundM(want, gen.map, i, j, k);
          if (margin <= 2e-6) {
            ASSERT_TRUE(got == core::kNoBrick || margin > -2e-6) << "coarse voxel " << i << "," << j << "," << k;
            if (got == core::kNoBrick) continue;
          }
        }
        ASSERT_EQ(got != core::kNoBrick, want.kept) << "coarse voxel " << i << "," << j << "," << k;
        candidates += want.candidate;
        const bool all_zero =
            want.candidate && std::all_of(want.codes.begin(), want.codes.end(), [](std::uint8_t c) { return c == 0; });
        dropped_solid += all_zero;
        dropped_other += want.candidate && !all_zero && !want.kept;
        if (!want.kept) continue;
        ++kept;
        const std::uint8_t* codes = gen.map.bricks.codes.data() + std::size_t{got} * 64;
        for (std::size_t f = 0; f < 64; ++f) {
          ASSERT_EQ(codes[f], want.codes[f]) << "fine centre " << f << " of coarse voxel " << i << "," << j << "," << k;
          saturated += want.codes[f] == 255;
          near_cap += want.codes[f] >= 250 && want.codes[f] < 255;
        }
        worst_slack = std::max(worst_slack, want.worst_slack_m);
        switching += want.nearest_changes;
        const tools::Vec3 c = tools::site::VoxelCentre(g, i, j, k);
        closed += c.z < -0.3 && c.x < -0.1;  // beside the heightfield, below the soil
      }
    }
  }
  EXPECT_EQ(gen.map.fine_candidates, candidates);
  EXPECT_EQ(gen.map.brick_voxels, kept);
  EXPECT_LE(gen.map.bricks.BrickCount(), kept);
  EXPECT_NEAR(gen.map.fine_worst_slack_m, worst_slack, 1e-12);
  // Every way a brick is decided occurs, and the codes reach the cap.
  EXPECT_GT(dropped_solid, 10u);
  EXPECT_EQ(dropped_other, 0u);  // only solid voxels go without a brick
  EXPECT_GT(closed, 10u);        // in the soil, outside any dig volume, bricks too
  EXPECT_GT(switching, 20u);
  EXPECT_GT(saturated, 100u);
  EXPECT_GT(near_cap, 20u);
}

}  // namespace
