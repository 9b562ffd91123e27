// The map's guarantee (method §2): for every voxel of small grids and every
// obstacle kind, code * δ never exceeds the exact distance from the voxel
// centre (placed by the core's own VoxelMapView::CentreOf) to the true
// surface, computed by an independent reference; and the slack stays below
// δ with full refinement, below ρ√3 + δ with a narrow refinement band.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/map/voxel_map.hpp"
#include "site_test_support.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/obstacles.hpp"
#include "tools/site/site.hpp"

namespace {

using namespace site_test;
using tools::site::GenerateSiteMap;
using tools::site::MapOptions;
using tools::site::ParseSite;
using tools::site::Site;

constexpr double kDeg = kPi / 180;

// Odd origin and ρ so voxel centres (origin + iρ + floor(ρ/2)) sit at
// no special place relative to the obstacles.
constexpr double kVoxel = 0.2371;
constexpr double kCoarse = 0.3371;  // for the slower multi-map tests

std::string SiteJson(const std::string& obstacles, double voxel = kVoxel) {
  return std::string(R"({"format": "stickslip-site/1", "name": "t", "grid": {"origin": [-3.013, -2.987, -2.004], )") +
         R"("extent": [5.7, 5.6, 4.4], "voxel": )" + std::to_string(voxel) + R"(, "code_step": 0.02}, )" +
         R"("machine": {"position": [0, 0, 0]}, "obstacles": [)" + obstacles + "]}";
}

using Reference = std::function<double(const Vec3&)>;

struct Observed {
  std::size_t violations = 0;
  double worst_excess = 0;  // max of code*δ - exact
  double worst_slack = 0;   // max of min(exact, 255δ) - code*δ
  Vec3 where;
};

Observed Check(const tools::site::SiteMap& map, const Reference& ref) {
  auto view = core::VoxelMapView::Create(map.geometry, map.codes.data(), map.codes.size());
  EXPECT_TRUE(view.ok());
  Observed o;
  const auto& g = map.geometry;
  const double delta = g.code_step_um * 1e-6;
  for (std::uint32_t k = 0; k < g.nz; ++k)
    for (std::uint32_t j = 0; j < g.ny; ++j)
      for (std::uint32_t i = 0; i < g.nx; ++i) {
        const core::Vec3Um c = view.value().CentreOf({i, j, k});
        const Vec3 p{c.x * 1e-6, c.y * 1e-6, c.z * 1e-6};
        const double exact = ref(p);
        const double stored = view.value().CodeAt({i, j, k}) * delta;
        if (stored > exact + 1e-9) {
          ++o.violations;
          if (stored - exact > o.worst_excess) {
            o.worst_excess = stored - exact;
            o.where = p;
          }
        }
        o.worst_slack = std::max(o.worst_slack, std::min(exact, 255 * delta) - stored);
      }
  return o;
}

struct KindCase {
  const char* name;
  std::string obstacles;
  Reference ref;
  double extra_slack;  // beyond δ: the wave's documented sag bound
};

std::vector<KindCase> Cases(const TempDir& dir) {
  std::vector<KindCase> cases;
  {
    const RefPose pose{Vec3{10, 20, 30} * kDeg, {0.3, -0.2, 0.1}};
    const auto tris = BoxMesh({-0.75, -0.5, -0.4}, {0.75, 0.5, 0.4}, pose);
    cases.push_back(
        {"box", R"({"type": "box", "position": [0.3, -0.2, 0.1], "rpy_deg": [10, 20, 30], "size": [1.5, 1.0, 0.8]})",
         [tris](const Vec3& p) { return MeshDistance(tris, p); }, 0});
  }
  {
    const RefPose pose{Vec3{30, 45, 0} * kDeg, {-0.4, 0.5, 0.2}};
    cases.push_back(
        {"cylinder",
         R"({"type": "cylinder", "position": [-0.4, 0.5, 0.2], "rpy_deg": [30, 45, 0], "radius": 0.6, "length": 1.8})",
         [pose](const Vec3& p) { return CylinderDistance(pose, 0.6, 1.8, p); }, 0});
  }
  {
    // L-shaped (non-convex) closed mesh from a binary STL, posed.
    tools::mesh::Mesh m;
    m.triangles = LPrism({-1.0, -1.0, -0.6}, 2.0, 1.2);
    dir.WriteBytes("l.stl", tools::mesh::BinaryStl(m));
    const RefPose pose{Vec3{0, 0, 15} * kDeg, {0.2, 0.1, 0.3}};
    tools::mesh::Mesh world;
    for (const auto& t : m.triangles)
      world.triangles.push_back({pose.ToWorld(t.a), pose.ToWorld(t.b), pose.ToWorld(t.c)});
    cases.push_back({"mesh", R"({"type": "mesh", "file": "l.stl", "position": [0.2, 0.1, 0.3], "heading_deg": 15})",
                     [world](const Vec3& p) { return MeshDistance(world, p); }, 0});
  }
  {
    // 8 x 7 ESRI grid, corner origin: samples at x = -2.5 + 0.35 + 0.7 c.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> h(-0.8, 0.3);
    const int cols = 8, rows = 7;
    std::vector<double> heights(cols * rows);
    std::string text = "ncols 8\nnrows 7\nxllcorner -2.5\nyllcorner -2.2\ncellsize 0.7\nNODATA_value -9999\n";
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const auto at = static_cast<std::size_t>(r * cols + c);
        heights[at] = h(rng);
        text += std::to_string(heights[at]) + (c + 1 < cols ? " " : "\n");
      }
    }
    dir.Write("terrain.asc", text);
    // Reparse the printed values exactly as the tool will see them.
    for (double& v : heights) v = std::stod(std::to_string(v));
    const double x0 = -2.5 + 0.35, y0 = -2.2 + 0.35, cell = 0.7, bottom = -1.6;
    auto sample = [=](int c, int r_south) {
      return Vec3{x0 + c * cell, y0 + r_south * cell,
                  heights[static_cast<std::size_t>((rows - 1 - r_south) * cols + c)]};
    };
    std::vector<Triangle> boundary;
    for (int r = 0; r + 1 < rows; ++r)
      for (int c = 0; c + 1 < cols; ++c) {
        boundary.push_back({sample(c, r), sample(c + 1, r), sample(c + 1, r + 1)});
        boundary.push_back({sample(c, r), sample(c + 1, r + 1), sample(c, r + 1)});
      }
    auto low = [bottom](Vec3 v) { return Vec3{v.x, v.y, bottom}; };
    auto wall = [&](Vec3 a, Vec3 b) {
      boundary.push_back({a, low(a), low(b)});
      boundary.push_back({a, low(b), b});
    };
    for (int c = 0; c + 1 < cols; ++c) {
      wall(sample(c, 0), sample(c + 1, 0));
      wall(sample(c, rows - 1), sample(c + 1, rows - 1));
    }
    for (int r = 0; r + 1 < rows; ++r) {
      wall(sample(0, r), sample(0, r + 1));
      wall(sample(cols - 1, r), sample(cols - 1, r + 1));
    }
    const double x1 = x0 + (cols - 1) * cell, y1 = y0 + (rows - 1) * cell;
    boundary.push_back({{x0, y0, bottom}, {x1, y0, bottom}, {x1, y1, bottom}});
    boundary.push_back({{x0, y0, bottom}, {x1, y1, bottom}, {x0, y1, bottom}});
    auto height = [=](double x, double y) {
      const double u = std::clamp((x - x0) / cell, 0.0, cols - 1.0), v = std::clamp((y - y0) / cell, 0.0, rows - 1.0);
      const int i = std::min(static_cast<int>(u), cols - 2), j = std::min(static_cast<int>(v), rows - 2);
      const double fu = u - i, fv = v - j;
      const double h00 = sample(i, j).z, h10 = sample(i + 1, j).z, h11 = sample(i + 1, j + 1).z,
                   h01 = sample(i, j + 1).z;
      return fu >= fv ? h00 + fu * (h10 - h00) + fv * (h11 - h10) : h00 + fv * (h01 - h00) + fu * (h11 - h01);
    };
    cases.push_back({"heightfield", R"({"type": "heightfield", "file": "terrain.asc", "bottom_z": -1.6})",
                     [=](const Vec3& p) {
                       if (p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1 && p.z >= bottom &&
                           p.z <= height(p.x, p.y)) {
                         return 0.0;
                       }
                       double best = 1e300;
                       for (const auto& t : boundary) best = std::min(best, tools::mesh::PointTriangleDistance(p, t));
                       return best;
                     },
                     0});
  }
  {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    std::vector<Vec3> pts;
    std::string text = "# x y z intensity\n";
    for (int i = 0; i < 80; ++i) {
      const Vec3 p{u(rng), u(rng), 0.5 * u(rng)};
      char line[128];
      std::snprintf(line, sizeof line, "%.6f, %.6f, %.6f, 17\n", p.x, p.y, p.z);
      text += line;
      pts.push_back({std::stod(std::to_string(p.x)), std::stod(std::to_string(p.y)), std::stod(std::to_string(p.z))});
    }
    // Reparse exactly: %.6f and to_string agree to 6 decimals.
    dir.Write("cloud.xyz", text);
    cases.push_back({"point_cloud", R"({"type": "point_cloud", "file": "cloud.xyz", "radius": 0.1})",
                     [pts](const Vec3& p) {
                       double best = 1e300;
                       for (const auto& q : pts) best = std::min(best, Norm(p - q));
                       return std::max(0.0, best - 0.1);
                     },
                     0});
  }
  {
    const RefPose pose{Vec3{0, 0, 20} * kDeg, {1.0, 0.2, 0.5}};
    const double L = 2, w = 2.5, d = 1.0, top = 0.3, t = 0.4;
    const std::vector<tools::mesh::Mesh> parts = {BoxMesh({-L, -w / 2, -d - t}, {t, w / 2, -d}, pose),
                                                  BoxMesh({0, -w / 2, -d - t}, {t, w / 2, top}, pose)};
    cases.push_back(
        {"corner",
         R"({"type": "corner", "position": [1.0, 0.2, 0.5], "heading_deg": 20, "length": 2, "width": 2.5, "depth": 1.0, "height": 0.3, "thickness": 0.4})",
         [parts](const Vec3& p) { return UnionDistance(parts, p); }, 0});
  }
  {
    const RefPose pose{Vec3{0, 0, -30} * kDeg, {-2.0, 0.5, 0.6}};
    const double L = 3, w = 1.2, d = 1.0, top = 0.2, t = 0.3;
    const std::vector<tools::mesh::Mesh> parts = {BoxMesh({0, -w / 2 - t, -d - t}, {L, w / 2 + t, -d}, pose),
                                                  BoxMesh({0, w / 2, -d - t}, {L, w / 2 + t, top}, pose),
                                                  BoxMesh({0, -w / 2 - t, -d - t}, {L, -w / 2, top}, pose)};
    cases.push_back(
        {"trench",
         R"({"type": "trench", "position": [-2.0, 0.5, 0.6], "heading_deg": -30, "length": 3, "width": 1.2, "depth": 1.0, "height": 0.2, "thickness": 0.3})",
         [parts](const Vec3& p) { return UnionDistance(parts, p); }, 0});
  }
  {
    const RefWave wave{{Vec3{0, 0, 10} * kDeg, {-2.0, -1.0, 0.5}}, 4.0, 2.0, 1.0, 0.3, 1.5, 30 * kDeg, 0.4};
    cases.push_back(
        {"wave",
         R"({"type": "wave", "position": [-2.0, -1.0, 0.5], "heading_deg": 10, "length": 4, "width": 2, "depth": 1.0, "amplitude": 0.3, "wavelength": 1.5, "phase_deg": 30, "thickness": 0.4})",
         [wave](const Vec3& p) { return wave.Distance(p); }, 5e-4});
  }
  return cases;
}

TEST(SiteMap, CodesNeverExceedTheExactDistanceForEveryKind) {
  TempDir dir;
  const auto cases = Cases(dir);
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const Site site = ParseSite(SiteJson(c.obstacles), dir.dir() + "/site.json", dir.dir());
    MapOptions opt;
    opt.slack_samples = 0;  // the independent reference judges, not the generator's own re-check
    const auto map = GenerateSiteMap(site, opt);
    const Observed o = Check(map, c.ref);
    EXPECT_EQ(o.violations, 0u) << "worst excess " << o.worst_excess << " m at (" << o.where.x << ", " << o.where.y
                                << ", " << o.where.z << ")";
    // Exact refinement: only the quantisation step (and 1 µm of rounding
    // margin) separates code * δ from the truth.
    EXPECT_LE(o.worst_slack, 0.02 + 2e-6 + c.extra_slack);
    EXPECT_LE(map.worst_slack_m, 0.02 + 2e-6 + c.extra_slack);
    EXPECT_GT(map.occupied_voxels, 0u);
    EXPECT_GT(std::count(map.codes.begin(), map.codes.end(), std::uint8_t{0}), 0);
  }
}

TEST(SiteMap, NarrowRefinementBandStaysConservative) {
  TempDir dir;
  const auto cases = Cases(dir);
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const Site site = ParseSite(SiteJson(c.obstacles, kCoarse), dir.dir() + "/site.json", dir.dir());
    MapOptions opt;
    opt.refine_band_m = 0.3;
    opt.slack_samples = 0;
    const auto map = GenerateSiteMap(site, opt);
    const Observed o = Check(map, c.ref);
    EXPECT_EQ(o.violations, 0u) << "worst excess " << o.worst_excess;
    // Far field keeps EDT - ρ√3/2: at most ρ√3 below the truth, plus δ.
    EXPECT_LE(o.worst_slack, kCoarse * std::sqrt(3.0) + 0.02 + 2e-6 + c.extra_slack);
    EXPECT_LT(map.refined_voxels, map.codes.size());
  }
}

TEST(SiteMap, AllKindsTogetherAreTheirUnion) {
  TempDir dir;
  const auto cases = Cases(dir);
  std::string all;
  for (const auto& c : cases) all += (all.empty() ? "" : ", ") + c.obstacles;
  const Site site = ParseSite(SiteJson(all, kCoarse), dir.dir() + "/site.json", dir.dir());
  MapOptions opt;
  opt.threads = 2;
  const auto map = GenerateSiteMap(site, opt);
  const Observed o = Check(map, [&cases](const Vec3& p) {
    double best = 1e300;
    for (const auto& c : cases) best = std::min(best, c.ref(p));
    return best;
  });
  EXPECT_EQ(o.violations, 0u);
  EXPECT_LE(o.worst_slack, 0.02 + 2e-6 + 5e-4);
}

TEST(SiteMap, ObstaclesBeyondTheMapAreSeen) {
  // The map's x range ends at -3.013 + 25 * 0.2371 = 2.9145 m. One box
  // lies wholly beyond it, one straddles the -y face and sticks out far.
  TempDir dir;
  const std::string obstacles = R"({"type": "box", "position": [3.3, 0, 0], "size": [0.5, 2, 2]},)"
                                R"({"type": "box", "position": [0, -8, 0], "size": [1, 11, 1]})";
  const Site site = ParseSite(SiteJson(obstacles), dir.dir() + "/site.json", dir.dir());
  const auto map = GenerateSiteMap(site, MapOptions{});
  const auto t1 = BoxMesh({-0.25, -1, -1}, {0.25, 1, 1}, {{0, 0, 0}, {3.3, 0, 0}});
  const auto t2 = BoxMesh({-0.5, -5.5, -0.5}, {0.5, 5.5, 0.5}, {{0, 0, 0}, {0, -8, 0}});
  const Observed o = Check(map, [&](const Vec3& p) { return std::min(MeshDistance(t1, p), MeshDistance(t2, p)); });
  EXPECT_EQ(o.violations, 0u) << "worst excess " << o.worst_excess << " at x " << o.where.x;
  EXPECT_LE(o.worst_slack, 0.02 + 2e-6);
  EXPECT_GT(map.padded_voxels, map.codes.size());
  // The voxel nearest the outside box, on the +x face, is close to it.
  const auto& g = map.geometry;
  const std::size_t j = g.ny / 2, k = g.nz / 2;
  EXPECT_LT(map.codes[(k * g.ny + j) * g.nx + g.nx - 1], 40);
}

TEST(SiteMap, EmptySiteSaturates) {
  TempDir dir;
  const Site site = ParseSite(SiteJson(""), dir.dir() + "/site.json", dir.dir());
  const auto map = GenerateSiteMap(site, MapOptions{});
  EXPECT_EQ(std::count(map.codes.begin(), map.codes.end(), std::uint8_t{255}),
            static_cast<std::ptrdiff_t>(map.codes.size()));
}

TEST(SiteMap, ThreadCountDoesNotChangeTheMap) {
  TempDir dir;
  const auto cases = Cases(dir);
  std::string all;
  for (const auto& c : cases) all += (all.empty() ? "" : ", ") + c.obstacles;
  const Site site = ParseSite(SiteJson(all, kCoarse), dir.dir() + "/site.json", dir.dir());
  MapOptions one, three;
  one.threads = 1;
  three.threads = 3;
  EXPECT_EQ(GenerateSiteMap(site, one).codes, GenerateSiteMap(site, three).codes);
}

TEST(SiteMap, MemoryBudgetNamesTheNeedAndAResolutionThatFits) {
  TempDir dir;
  const Site site = ParseSite(SiteJson(R"({"type": "box", "position": [0, 0, 0], "size": [1, 1, 1]})"),
                              dir.dir() + "/site.json", dir.dir());
  MapOptions opt;
  opt.memory_budget_bytes = 20e3;  // 20 kB
  opt.voxel_override_m = 0.1;
  try {
    (void)GenerateSiteMap(site, opt);
    FAIL() << "expected a memory budget error";
  } catch (const tools::ToolError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("grid.voxel"), std::string::npos) << m;
    EXPECT_NE(m.find("needs"), std::string::npos) << m;
    EXPECT_NE(m.find("would fit"), std::string::npos) << m;
    // The suggested ρ really fits.
    const auto pos = m.find("ρ >= ");
    ASSERT_NE(pos, std::string::npos) << m;
    const double fit = std::stod(m.substr(pos + std::string("ρ >= ").size()));
    EXPECT_LE(tools::site::EstimateMapBytes(site, fit), opt.memory_budget_bytes);
    EXPECT_GT(tools::site::EstimateMapBytes(site, 0.1), opt.memory_budget_bytes);
  }
}

}  // namespace
