// Closed meshes that intersect or fold onto themselves: several overlapping
// box shells in one STL (a limb passing into a body) and a pentagram prism
// (its side faces cross, its core is wrapped twice). The truth is analytic,
// computed here from the solids' parameters, never by the mesh code: inside
// and outside must match it, distances must be exact, and no voxel centre of
// a map may get a clearance above the exact distance to the union solid.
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

// A posed box: truth by its local coordinates.
struct RefBox {
  RefPose pose;
  Vec3 lo, hi;
  bool Inside(const Vec3& p) const {
    const Vec3 l = pose.ToLocal(p);
    return l.x >= lo.x && l.x <= hi.x && l.y >= lo.y && l.y <= hi.y && l.z >= lo.z && l.z <= hi.z;
  }
  double Distance(const Vec3& p) const {
    const Vec3 l = pose.ToLocal(p);
    const double dx = std::max({lo.x - l.x, 0.0, l.x - hi.x}), dy = std::max({lo.y - l.y, 0.0, l.y - hi.y}),
                 dz = std::max({lo.z - l.z, 0.0, l.z - hi.z});
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  // Distance to the box's boundary (inside or out).
  double Boundary(const Vec3& p) const {
    if (!Inside(p)) return Distance(p);
    const Vec3 l = pose.ToLocal(p);
    return std::min({l.x - lo.x, hi.x - l.x, l.y - lo.y, hi.y - l.y, l.z - lo.z, hi.z - l.z});
  }
};

// A body, a limb passing into it and out through its side, and an arm at
// 35 degrees crossing both: three shells, one file.
std::vector<RefBox> LimbBoxes() {
  return {{{{0, 0, 0}, {0, 0, 0}}, {-1.0, -0.5, -0.5}, {1.0, 0.5, 0.5}},
          {{{0, 0, 0}, {0, 0, 0}}, {0.5, -0.25, -0.125}, {2.0, 0.25, 0.875}},
          {{Vec3{0, 0, 35} * kDeg, {-0.5, 0.1, 0.05}}, {-1.0, -0.15, -0.2}, {1.0, 0.15, 0.2}}};
}

std::vector<Triangle> Triangles(const std::vector<RefBox>& boxes) {
  std::vector<Triangle> t;
  for (const auto& b : boxes) {
    for (const auto& tri : BoxTriangles(b.lo, b.hi, b.pose)) t.push_back(tri);
  }
  return t;
}

// Pentagram {5/2} of circumradius r extruded over z in [z0, z1], caps as
// fans from the centre: a closed, consistently oriented mesh whose side
// faces cut through each other; the central pentagon is wrapped twice.
struct Star {
  double r = 1.0, z0 = -0.4, z1 = 0.6;
  Vec3 Vertex(int i, double z) const {  // star order: every second pentagon corner
    const double a = (90.0 + 144.0 * i) * kDeg;
    return {r * std::cos(a), r * std::sin(a), z};
  }
  std::vector<Triangle> Triangles() const {
    std::vector<Triangle> t;
    const Vec3 top{0, 0, z1}, bottom{0, 0, z0};
    for (int i = 0; i < 5; ++i) {
      const int j = (i + 1) % 5;
      t.push_back({top, Vertex(i, z1), Vertex(j, z1)});
      t.push_back({bottom, Vertex(j, z0), Vertex(i, z0)});
      t.push_back({Vertex(i, z0), Vertex(j, z0), Vertex(j, z1)});
      t.push_back({Vertex(i, z0), Vertex(j, z1), Vertex(i, z1)});
    }
    return t;
  }
  // Nonzero rule on the star polygon: the 2-D winding number by angles.
  bool Inside(const Vec3& p) const {
    if (p.z < z0 || p.z > z1) return false;
    double turn = 0;
    for (int i = 0; i < 5; ++i) {
      const Vec3 a = Vertex(i, 0) - Vec3{p.x, p.y, 0}, b = Vertex((i + 1) % 5, 0) - Vec3{p.x, p.y, 0};
      turn += std::atan2(a.x * b.y - a.y * b.x, a.x * b.x + a.y * b.y);
    }
    return std::fabs(turn) > kPi;
  }
};

// The limb boxes' truth: inside any box; the distance to the union is the
// least box distance; the boundary distance, for the depth bound.
bool InsideBoxes(const std::vector<RefBox>& boxes, const Vec3& p) {
  return std::any_of(boxes.begin(), boxes.end(), [&](const RefBox& b) { return b.Inside(p); });
}
double BoxesDistance(const std::vector<RefBox>& boxes, const Vec3& p) {
  double d = 1e300;
  for (const auto& b : boxes) d = std::min(d, b.Distance(p));
  return d;
}
double NearestTriangle(const std::vector<Triangle>& tris, const Vec3& p) {
  double d = 1e300;
  for (const auto& t : tris) d = std::min(d, tools::mesh::PointTriangleDistance(p, t));
  return d;
}

std::string WriteStl(const TempDir& dir, const char* name, const std::vector<Triangle>& tris) {
  tools::mesh::Mesh m;
  m.triangles = tris;
  // ASCII with 17 digits: the file holds the test's coordinates exactly.
  return dir.Write(name, tools::mesh::AsciiStl(m));
}

std::string SiteJson(const std::string& obstacles, double voxel) {
  char grid[256];
  std::snprintf(grid, sizeof grid,
                R"("grid": {"origin": [-2.013, -1.507, -1.004], "extent": [4.5, 3.0, 2.5], "voxel": %.4f, )"
                R"("code_step": 0.016}, )",
                voxel);
  return std::string(R"({"format": "stickslip-site/1", "name": "t", )") + grid +
         R"("machine": {"position": [0, 0, 0]}, "obstacles": [)" + obstacles + "]}";
}

std::vector<Vec3> RandomPoints(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-2.2, 2.3), y(-1.5, 1.5), z(-1.0, 1.3);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) pts.push_back({x(rng), y(rng), z(rng)});
  return pts;
}

using Truth = std::function<bool(const Vec3&)>;
using Exact = std::function<double(const Vec3&)>;

// The obstacle's answers on random points against the truth.
void ExpectObstacleRight(const tools::site::Obstacle& o, const Truth& inside, const Exact& distance,
                         const Exact& boundary) {
  std::size_t wrong_sign = 0, checked_inside = 0;
  for (const Vec3& p : RandomPoints(4000, 7)) {
    if (boundary(p) < 1e-6) continue;  // on the surface either answer is right
    const bool want = inside(p);
    checked_inside += want ? 1 : 0;
    const tools::site::Probe q = o.Query(p, 1e9);
    if (o.Inside(p) != want || (q.distance_m == 0) != want) ++wrong_sign;
    EXPECT_LE(q.distance_m, distance(p) + 1e-9) << p.x << " " << p.y << " " << p.z;
    EXPECT_GE(q.distance_m, distance(p) - 1e-9) << p.x << " " << p.y << " " << p.z;
    // The depth is a lower bound on the distance to the outside.
    if (want) {
      EXPECT_LE(q.depth_m, boundary(p) + 1e-9) << p.x << " " << p.y << " " << p.z;
    }
  }
  EXPECT_EQ(wrong_sign, 0u);
  EXPECT_GT(checked_inside, 100u);  // the test sees the solid
}

// Every voxel centre: code * δ <= the exact distance to the union solid,
// and 0 where the centre is inside it.
void ExpectMapSafe(const Site& site, const Truth& inside, const Exact& distance) {
  MapOptions opt;
  opt.threads = 2;
  tools::site::SiteMap map;
  ASSERT_NO_THROW(map = GenerateSiteMap(site, opt));
  auto view = core::VoxelMapView::Create(map.geometry, map.codes.data(), map.codes.size());
  ASSERT_TRUE(view.ok());
  const auto& g = map.geometry;
  const double delta = g.code_step_um * 1e-6;
  std::size_t over = 0, inside_nonzero = 0, inside_count = 0;
  double worst = 0;
  for (std::uint32_t k = 0; k < g.nz; ++k)
    for (std::uint32_t j = 0; j < g.ny; ++j)
      for (std::uint32_t i = 0; i < g.nx; ++i) {
        const core::Vec3Um c = view.value().CentreOf({i, j, k});
        const Vec3 p{c.x * 1e-6, c.y * 1e-6, c.z * 1e-6};
        const double stored = view.value().CodeAt({i, j, k}) * delta;
        const double exact = distance(p);
        if (stored > exact + 1e-9) {
          ++over;
          worst = std::max(worst, stored - exact);
        }
        if (inside(p)) {
          ++inside_count;
          if (stored > 0) ++inside_nonzero;
        }
      }
  EXPECT_EQ(over, 0u) << "worst excess " << worst << " m";
  EXPECT_EQ(inside_nonzero, 0u);
  EXPECT_GT(inside_count, 50u);
}

TEST(SelfIntersectingMesh, OverlappingShellsHaveTheUnionsInsideAndExactDistances) {
  const TempDir dir;
  const auto boxes = LimbBoxes();
  WriteStl(dir, "limbs.stl", Triangles(boxes));
  const Site site = ParseSite(SiteJson(R"({"type": "mesh", "name": "excavated robot", "file": "limbs.stl"})", 0.1),
                              dir.dir() + "/site.json", dir.dir());
  ASSERT_EQ(site.obstacles.size(), 1u);
  const auto inside = [&](const Vec3& p) { return InsideBoxes(boxes, p); };
  const auto distance = [&](const Vec3& p) { return BoxesDistance(boxes, p); };
  // The union's boundary is part of the faces; nearer faces inside the
  // other shells only make the depth bound smaller.
  const auto tris = Triangles(boxes);
  const auto boundary = [&](const Vec3& p) { return NearestTriangle(tris, p); };
  ExpectObstacleRight(*site.obstacles[0], inside, distance, boundary);
  // Points right in the overlaps, near the faces of the shell inside.
  for (const Vec3& p :
       {Vec3{0.52, 0, 0}, Vec3{0.6, 0.3, 0}, Vec3{0.9, 0.2, 0.45}, Vec3{-0.5, 0.1, 0.05}, Vec3{1.5, 0, 0.8}}) {
    EXPECT_TRUE(site.obstacles[0]->Inside(p)) << p.x << " " << p.y << " " << p.z;
    EXPECT_EQ(site.Distance(p), 0.0) << p.x << " " << p.y << " " << p.z;
  }
}

TEST(SelfIntersectingMesh, FoldedStarPrismIsSolidWhereverTheSurfaceWrapsAround) {
  const TempDir dir;
  const Star star;
  const auto tris = star.Triangles();
  WriteStl(dir, "star.stl", tris);
  const Site site =
      ParseSite(SiteJson(R"({"type": "mesh", "file": "star.stl"})", 0.1), dir.dir() + "/site.json", dir.dir());
  const auto inside = [&](const Vec3& p) { return star.Inside(p); };
  // Outside, the nearest face is on the solid (faces never leave it), so
  // the brute-force face distance is the exact distance.
  const auto distance = [&](const Vec3& p) { return star.Inside(p) ? 0.0 : NearestTriangle(tris, p); };
  const auto boundary = [&](const Vec3& p) { return NearestTriangle(tris, p); };
  ExpectObstacleRight(*site.obstacles[0], inside, distance, boundary);
  // The doubly wrapped core, next to the crossing side faces.
  for (const Vec3& p : {Vec3{0, 0, 0}, Vec3{0.05, 0.3, 0.1}, Vec3{-0.25, 0.05, 0.5}}) {
    EXPECT_TRUE(site.obstacles[0]->Inside(p));
  }
}

TEST(SelfIntersectingMesh, MapsNeverClaimClearanceInsideTheUnion) {
  const TempDir dir;
  const auto boxes = LimbBoxes();
  const Star star{0.7, -0.9, -0.3};  // below the limbs; posed by +shift in the site
  const Vec3 shift{0.3, 0.1, 0};
  WriteStl(dir, "limbs.stl", Triangles(boxes));
  WriteStl(dir, "star.stl", star.Triangles());
  const auto star_tris = star.Triangles();
  const auto inside = [&](const Vec3& p) { return InsideBoxes(boxes, p) || star.Inside(p - shift); };
  const auto distance = [&](const Vec3& p) {
    if (inside(p)) return 0.0;
    return std::min(BoxesDistance(boxes, p), NearestTriangle(star_tris, p - shift));
  };
  for (double voxel : {0.0937, 0.1437}) {
    SCOPED_TRACE(voxel);
    const Site site = ParseSite(SiteJson(R"({"type": "mesh", "file": "limbs.stl"}, )"
                                         R"({"type": "mesh", "file": "star.stl", "position": [0.3, 0.1, 0]})",
                                         voxel),
                                dir.dir() + "/site.json", dir.dir());
    ExpectMapSafe(site, inside, distance);
  }
}

// An obstacle whose distance query says "far" where its independent inside
// test says "inside": the generator must refuse, naming the obstacle and
// what to do, not write the table or say "internal error".
class ContradictoryObstacle final : public tools::site::Obstacle {
 public:
  tools::site::ObstacleKind Kind() const override { return tools::site::ObstacleKind::kMesh; }
  std::string Describe() const override { return "mesh \"folded\": 12 triangles from folded.stl"; }
  tools::site::Probe Query(const Vec3&, double cap) const override { return {std::min(cap, 5.0), 0}; }
  bool Inside(const Vec3&) const override { return false; }
  bool InsideIndependent(const Vec3& p) const override { return Norm(p) < 0.8; }
  tools::mesh::Aabb Bounds() const override { return {{-1, -1, -1}, {1, 1, 1}}; }
  std::vector<Triangle> Triangulate() const override { return {}; }
};

TEST(SelfIntersectingMesh, ContradictionNamesTheObstacleAndWhatToDo) {
  const TempDir dir;
  Site site = ParseSite(SiteJson("", 0.1437), dir.dir() + "/site.json", dir.dir());
  site.obstacles.push_back(std::make_unique<ContradictoryObstacle>());
  MapOptions opt;
  opt.slack_samples = 20000;
  try {
    (void)GenerateSiteMap(site, opt);
    FAIL() << "a contradictory obstacle must be refused";
  } catch (const tools::ToolError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("site.json: obstacles[0]"), std::string::npos) << what;
    EXPECT_NE(what.find("folded.stl"), std::string::npos) << what;
    EXPECT_NE(what.find("What to do"), std::string::npos) << what;
    EXPECT_EQ(what.find("internal error"), std::string::npos) << what;
  }
}

}  // namespace
