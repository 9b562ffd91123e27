// Obstacle queries against independent references on random points:
// distances exact (the wave: a lower bound within its sag), inside tests
// consistent, depth bounds never too deep; poses, soil and dig volumes.
#include <gtest/gtest.h>

#include "site_test_support.hpp"
#include "tools/site/geometry.hpp"
#include "tools/site/obstacles.hpp"
#include "tools/site/site.hpp"

namespace {

using namespace site_test;
using namespace tools::site;

constexpr double kDeg = kPi / 180;

// Random points in a box around `bounds`, half of them near the surface.
std::vector<Vec3> Points(const tools::mesh::Aabb& b, int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> pts;
  const Vec3 lo = b.min - Vec3{1, 1, 1}, hi = b.max + Vec3{1, 1, 1};
  for (int i = 0; i < n; ++i) {
    pts.push_back({lo.x + u(rng) * (hi.x - lo.x), lo.y + u(rng) * (hi.y - lo.y), lo.z + u(rng) * (hi.z - lo.z)});
  }
  return pts;
}

// The lower bound a fine code stores for a cube (Obstacle::CubeDistanceBelow)
// never exceeds the reference distance anywhere in the cube (7^3 points of
// it, its corners among them), is -1 exactly where the centre is inside,
// and is never worse than the Lipschitz bound from the centre.
void ExpectCubeBoundsHold(const Obstacle& o, const std::function<double(const Vec3&)>& ref, double tolerance_below,
                          std::uint32_t seed) {
  const std::vector<Vec3> centres = Points(o.Bounds(), 200, seed + 100);
  for (const double half : {0.0125, 0.06}) {
    for (const Vec3& c : centres) {
      const double bound = o.CubeDistanceBelow(c, half, 1e9);
      const double at_centre = ref(c);
      if (at_centre <= 0) {
        ASSERT_EQ(bound, -1.0) << o.Describe() << " inside at " << c.x << " " << c.y << " " << c.z;
        continue;
      }
      ASSERT_GE(bound, std::max(0.0, at_centre - tolerance_below - std::sqrt(3.0) * half) - 1e-9) << o.Describe();
      double nearest = at_centre;
      for (int i = 0; i < 343; ++i) {
        const Vec3 q = c + Vec3{(i % 7 - 3) / 3.0, (i / 7 % 7 - 3) / 3.0, (i / 49 - 3) / 3.0} * half;
        nearest = std::min(nearest, ref(q));
      }
      ASSERT_LE(bound, nearest + 1e-9) << o.Describe() << " cube " << half << " at " << c.x << " " << c.y << " " << c.z;
      ASSERT_LE(o.CubeDistanceBelow(c, half, 0.05), 0.05) << o.Describe();
    }
  }
}

void ExpectMatches(const Obstacle& o, const std::function<double(const Vec3&)>& ref, double tolerance_below,
                   std::uint32_t seed) {
  for (const Vec3& p : Points(o.Bounds(), 3000, seed)) {
    const double want = ref(p);
    const Probe q = o.Query(p, 1e9);
    ASSERT_LE(q.distance_m, want + 1e-9) << o.Describe() << " at " << p.x << " " << p.y << " " << p.z;
    ASSERT_GE(q.distance_m, want - tolerance_below - 1e-9)
        << o.Describe() << " at " << p.x << " " << p.y << " " << p.z << " tolerance " << tolerance_below;
    ASSERT_DOUBLE_EQ(o.Distance(p), q.distance_m);
    // A capped query never claims more than the cap or the truth.
    const Probe capped = o.Query(p, 0.25);
    ASSERT_LE(capped.distance_m, std::min(0.25, want) + 1e-9);
    ASSERT_GE(capped.distance_m, std::min(0.25, want - tolerance_below) - 1e-9);
    if (want > 1e-6) {
      ASSERT_FALSE(o.Inside(p)) << o.Describe();
      ASSERT_EQ(q.depth_m, 0.0);
    }
    if (q.depth_m > 0) {
      // Every point within the depth bound is inside.
      for (const Vec3& d : {Vec3{1, 0, 0}, Vec3{0, -1, 0}, Vec3{0, 0, 1}, Normalized(Vec3{1, 1, -1})}) {
        ASSERT_NEAR(ref(p + d * (q.depth_m * 0.999)), 0.0, 1e-9) << o.Describe();
      }
    }
    if (o.Inside(p)) {
      ASSERT_LE(want, 1e-9);
    }
  }
  ExpectCubeBoundsHold(o, ref, tolerance_below, seed);
}

TEST(Obstacles, BoxIsExact) {
  const Vec3 rpy = Vec3{10, -25, 70} * kDeg, t{1, 2, 3};
  auto box = MakeBox(Pose::FromRpy(rpy, t), {2, 1, 0.5});
  const auto tris = BoxMesh({-1, -0.5, -0.25}, {1, 0.5, 0.25}, {rpy, t});
  ExpectMatches(
      *box, [&](const Vec3& p) { return MeshDistance(tris, p); }, 0, 1);
  ASSERT_EQ(box->Primitives().size(), 1u);
  EXPECT_EQ(box->Triangulate().size(), 12u);
}

// Facing an axis-aligned face, a box's cube bound is the cube's exact gap:
// the distance at the centre less the half edge, where the Lipschitz bound
// would take √3 times that.
TEST(Obstacles, ABoxGivesTheExactGapOfACubeFacingItsFace) {
  auto box = MakeBox(Pose::FromRpy({0, 0, 0}, {1, 2, 3}), {2, 1, 0.5});
  EXPECT_NEAR(box->CubeDistanceBelow({1.3, 2.2, 3.25 + 0.1}, 0.0125, 1e9), 0.1 - 0.0125, 1e-12);
  EXPECT_NEAR(box->CubeDistanceBelow({2.0 + 0.2, 2.1, 3.0}, 0.05, 1e9), 0.2 - 0.05, 1e-12);
  // Off a corner, along the diagonal, the gap is the corner's distance to the cube's.
  EXPECT_NEAR(box->CubeDistanceBelow({2.1, 2.6, 3.35}, 0.05, 1e9), std::sqrt(3 * 0.05 * 0.05), 1e-12);
  // A quarter turn about z keeps the faces axis-aligned.
  auto turned = MakeBox(Pose::FromRpy({0, 0, 90 * kDeg}, {1, 2, 3}), {2, 1, 0.5});
  EXPECT_NEAR(turned->CubeDistanceBelow({1.0 + 0.5 + 0.1, 2.3, 3.0}, 0.0125, 1e9), 0.1 - 0.0125, 1e-12);
  EXPECT_EQ(box->CubeDistanceBelow({1, 2, 3}, 0.0125, 1e9), -1.0);
}

// Above the wave's crest the cube's gap is the height less the half edge,
// within the chord sag; the Lipschitz bound would lose √3 times the half edge.
TEST(Obstacles, AWaveGivesTheGapOfACubeAboveItsCrest) {
  const WaveParams w{5, 2, 1.2, 0.4, 1.7, 0, 0.5};
  auto wave = MakeWave(Pose::FromRpy({0, 0, 0}, {0, 0, 0}), w);
  const double crest_x = 1.7 / 4, crest_z = -1.2 + 0.4, sag = WaveSagBoundM(w);
  const double bound = wave->CubeDistanceBelow({crest_x, 0.3, crest_z + 0.1}, 0.0125, 1e9);
  EXPECT_LE(bound, 0.1 - 0.0125 + 1e-9);
  EXPECT_GE(bound, 0.1 - 0.0125 - 2 * sag - 1e-9);
  // Beside the wave's side face (y = 1), level with the floor's mean.
  EXPECT_NEAR(wave->CubeDistanceBelow({2.0, 1.2, -1.5}, 0.0125, 1e9), 0.2 - 0.0125, 1e-9);
  EXPECT_EQ(wave->CubeDistanceBelow({crest_x, 0, crest_z - 0.1}, 0.0125, 1e9), -1.0);
}

TEST(Obstacles, CylinderIsExact) {
  const Vec3 rpy = Vec3{40, 10, -20} * kDeg, t{-1, 0, 2};
  auto cyl = MakeCylinder(Pose::FromRpy(rpy, t), 0.7, 2.0);
  ExpectMatches(
      *cyl,
      [&](const Vec3& p) {
        return CylinderDistance({rpy, t}, 0.7, 2.0, p);
      },
      0, 2);
  EXPECT_EQ(cyl->Primitives()[0].shape, Primitive::Shape::kCylinder);
}

TEST(Obstacles, ClosedMeshMatchesBruteForceAndWindingNumber) {
  tools::mesh::Mesh m;
  m.triangles = LPrism({0, 0, 0}, 2.0, 1.0);
  // A second, separate component: a posed box.
  for (const auto& t : BoxTriangles({0, 0, 0}, {0.5, 0.7, 0.3}, {Vec3{0.3, 0.2, 0.1}, {3, 0, 0}})) {
    m.triangles.push_back(t);
  }
  auto mesh = MakeMesh(m);
  ExpectMatches(
      *mesh, [&](const Vec3& p) { return MeshDistance(m, p); }, 0, 3);
  // Points exactly on the reflex edge's plane and a vertex's axes.
  for (const Vec3& p : {Vec3{1, 1, 0.5}, Vec3{1.0, 1.5, 0.5}, Vec3{1.5, 1.0, 0.5}, Vec3{0.5, 0.5, 0.5},
                        Vec3{1.2, 1.2, 0.5}, Vec3{-0.1, -0.1, -0.1}}) {
    EXPECT_NEAR(mesh->Distance(p), MeshDistance(m, p), 1e-12);
  }
}

TEST(Obstacles, PointCloudMatchesBruteForce) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<Vec3> pts;
  for (int i = 0; i < 500; ++i) pts.push_back({u(rng), u(rng), u(rng)});
  // A scanned wall: points on a thin plane, queried from far off it (the
  // kd-tree prunes on subtree boxes).
  std::vector<Vec3> wall;
  for (int i = 0; i < 400; ++i) wall.push_back({0.01 * u(rng), u(rng), u(rng)});
  auto planar = MakePointCloud(wall, 0.0);
  ExpectMatches(
      *planar,
      [&](const Vec3& p) {
        double best = 1e300;
        for (const auto& q : wall) best = std::min(best, Norm(p - q));
        return best;
      },
      0, 14);
  for (double r : {0.0, 0.15}) {
    auto cloud = MakePointCloud(pts, r);
    ExpectMatches(
        *cloud,
        [&](const Vec3& p) {
          double best = 1e300;
          for (const auto& q : pts) best = std::min(best, Norm(p - q));
          return std::max(0.0, best - r);
        },
        0, 4);
  }
}

TEST(Obstacles, HeightfieldIsExactAndInterpolatesAsDocumented) {
  HeightGrid g;
  g.cols = 4;
  g.rows = 3;
  g.x0 = 1;
  g.y0 = 2;
  g.cell = 0.5;
  // North row first: row 0 is y = 3.0, row 2 is y = 2.0.
  g.heights = {0.4, 0.1, 0.0, 0.2,  //
               0.3, 0.6, 0.2, 0.1,  //
               0.0, 0.2, 0.5, 0.3};
  EXPECT_DOUBLE_EQ(g.Height(1.0, 2.0), 0.0);  // south-west sample
  EXPECT_DOUBLE_EQ(g.Height(2.5, 3.0), 0.2);  // north-east sample
  EXPECT_DOUBLE_EQ(g.Height(1.5, 2.5), 0.6);
  // Cell (0, 0): corners sw 0.0, se 0.2, ne 0.6, nw 0.3, diagonal sw-ne.
  EXPECT_NEAR(g.Height(1.0 + 0.5 * 0.75, 2.0 + 0.5 * 0.25), 0.75 * 0.2 + 0.25 * (0.6 - 0.2), 1e-12);
  EXPECT_NEAR(g.Height(1.0 + 0.5 * 0.25, 2.0 + 0.5 * 0.75), 0.75 * 0.3 + 0.25 * (0.6 - 0.3), 1e-12);
  EXPECT_DOUBLE_EQ(g.Height(-5, 2.0), 0.0);  // clamped
  auto hf = MakeHeightfield(g, -0.5);
  const auto tris = hf->Triangulate();
  ExpectMatches(
      *hf,
      [&](const Vec3& p) {
        if (p.x >= 1 && p.x <= 2.5 && p.y >= 2 && p.y <= 3 && p.z >= -0.5 && p.z <= g.Height(p.x, p.y)) {
          return 0.0;
        }
        double best = 1e300;
        for (const auto& t : tris) best = std::min(best, tools::mesh::PointTriangleDistance(p, t));
        return best;
      },
      0, 5);
  // The triangulation is the boundary: top, 4 walls, bottom.
  EXPECT_EQ(tris.size(), 2u * 3 * 2 + 2u * 2 * (3 + 2) + 2u);
}

// Over a flat terrain, beside a mesh's face and above a sheet, a cube's
// bound is its exact gap: the distance at the centre less the half edge,
// where the Lipschitz bound would take √3 times that.
TEST(Obstacles, TriangleBoundedKindsGiveTheExactGapOfACubeFacingAFace) {
  HeightGrid g;
  g.cols = 5;
  g.rows = 5;
  g.x0 = 0;
  g.y0 = 0;
  g.cell = 0.5;
  g.heights.assign(25, 0.3);
  auto flat = MakeHeightfield(g, -1);
  EXPECT_NEAR(flat->CubeDistanceBelow({1.1, 0.9, 0.3 + 0.1}, 0.0125, 1e9), 0.1 - 0.0125, 1e-12);
  EXPECT_NEAR(flat->CubeDistanceBelow({2.0 + 0.2, 1.3, 0.0}, 0.05, 1e9), 0.2 - 0.05, 1e-12);  // its side wall
  EXPECT_EQ(flat->CubeDistanceBelow({1.1, 0.9, 0.2}, 0.0125, 1e9), -1.0);
  EXPECT_NEAR(flat->CubeDistanceBelow({1.1, 0.9, 0.4}, 0.0125, 0.05), 0.05, 1e-12);  // capped

  tools::mesh::Mesh m;
  m.triangles = BoxTriangles({0, 0, 0}, {0.5, 0.7, 0.3}, {Vec3{0, 0, 0}, {3, 0, 0}});
  auto box = MakeMesh(m);
  EXPECT_NEAR(box->CubeDistanceBelow({3.1, 0.2, 0.3 + 0.15}, 0.0125, 1e9), 0.15 - 0.0125, 1e-12);
  EXPECT_EQ(box->CubeDistanceBelow({3.1, 0.2, 0.1}, 0.0125, 1e9), -1.0);

  MeshShape plate;
  plate.solid = false;
  plate.thickness_m = 0.1;
  plate.surface = {{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}}, {{0, 0, 0}, {2, 2, 0}, {0, 2, 0}}};
  auto sheet = MakeMeshShape(plate);
  EXPECT_NEAR(sheet->CubeDistanceBelow({0.7, 1.3, -0.25}, 0.0125, 1e9), 0.25 - 0.05 - 0.0125, 1e-12);
  EXPECT_EQ(sheet->CubeDistanceBelow({0.7, 1.3, 0.04}, 0.0125, 1e9), -1.0);
  ExpectMatches(
      *sheet,
      [&](const Vec3& p) {
        double best = 1e300;
        for (const auto& t : plate.surface) best = std::min(best, tools::mesh::PointTriangleDistance(p, t));
        return std::max(0.0, best - 0.05);
      },
      0, 21);
}

// A point cloud's cube bound is the cube's exact distance to the nearest
// ball: facing one along an axis, and off a corner of the cube.
TEST(Obstacles, APointCloudGivesTheExactGapOfACube) {
  auto cloud = MakePointCloud({{0, 0, 0}, {3, 0, 0}}, 0.1);
  EXPECT_NEAR(cloud->CubeDistanceBelow({0.5, 0.01, -0.005}, 0.0125, 1e9), 0.5 - 0.0125 - 0.1, 1e-12);
  EXPECT_NEAR(cloud->CubeDistanceBelow({0.3, 0.3, 0.3}, 0.05, 1e9), std::sqrt(3 * 0.25 * 0.25) - 0.1, 1e-12);
  EXPECT_NEAR(cloud->CubeDistanceBelow({2.6, 0, 0}, 0.05, 1e9), 0.35 - 0.1, 1e-12);  // the second point
  EXPECT_EQ(cloud->CubeDistanceBelow({0.05, 0, 0}, 0.0125, 1e9), -1.0);
  EXPECT_NEAR(cloud->CubeDistanceBelow({0.5, 0, 0}, 0.0125, 0.2), 0.2, 1e-12);  // capped
}

// The cube-to-triangle bound never exceeds the exact distance from any of
// 7^3 points of the cube, for random and nearly degenerate triangles.
TEST(Geometry, ACubesGapToATriangleIsALowerBound) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1, 1);
  int tight = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    // A third of them slivers: c a hair off the segment ab.
    const Vec3 c =
        n % 3 == 0 ? a + (b - a) * 0.5 + Vec3{1e-9 * u(rng), 1e-9 * u(rng), 0} : Vec3{u(rng), u(rng), u(rng)};
    const tools::mesh::Triangle t{a, b, c};
    const Vec3 centre{1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)};
    const double half = 0.01 + 0.2 * (u(rng) + 1) / 2;
    const double bound = geo::CubeTriangleGapBelow(centre, half, t);
    double nearest = 1e300;
    for (int i = 0; i < 343; ++i) {
      const Vec3 q = centre + Vec3{(i % 7 - 3) / 3.0, (i / 7 % 7 - 3) / 3.0, (i / 49 - 3) / 3.0} * half;
      nearest = std::min(nearest, tools::mesh::PointTriangleDistance(q, t));
    }
    ASSERT_GE(bound, 0.0);
    ASSERT_LE(bound, nearest + 1e-12) << n;
    const double lipschitz = tools::mesh::PointTriangleDistance(centre, t) - std::sqrt(3.0) * half;
    ASSERT_GE(bound, lipschitz - 1e-12) << n;
    tight += bound > lipschitz + 1e-3 ? 1 : 0;
  }
  EXPECT_GT(tight, 1000);  // it gains on most
}

TEST(Obstacles, StencilsAreTheirDocumentedSlabs) {
  const RefPose pose{Vec3{0, 0, 35} * kDeg, {2, 1, 0.2}};
  const Pose p = Pose::FromRpy(pose.rpy, pose.t);
  {
    CornerParams c{3, 2, 1.5, 0.4, 0.5};
    auto corner = MakeCorner(p, c);
    const std::vector<tools::mesh::Mesh> parts = {BoxMesh({-3, -1, -2.0}, {0.5, 1, -1.5}, pose),
                                                  BoxMesh({0, -1, -2.0}, {0.5, 1, 0.4}, pose)};
    ExpectMatches(
        *corner, [&](const Vec3& q) { return UnionDistance(parts, q); }, 0, 6);
    EXPECT_TRUE(corner->IsStencil());
    EXPECT_EQ(corner->Primitives().size(), 2u);
  }
  {
    TrenchParams t{4, 1.2, 1.0, 0.0, 0.3};
    auto trench = MakeTrench(p, t);
    const std::vector<tools::mesh::Mesh> parts = {BoxMesh({0, -0.9, -1.3}, {4, 0.9, -1.0}, pose),
                                                  BoxMesh({0, 0.6, -1.3}, {4, 0.9, 0.0}, pose),
                                                  BoxMesh({0, -0.9, -1.3}, {4, -0.6, 0.0}, pose)};
    ExpectMatches(
        *trench, [&](const Vec3& q) { return UnionDistance(parts, q); }, 0, 7);
  }
  {
    WaveParams w{5, 2, 1.2, 0.4, 1.7, 20 * kDeg, 0.5};
    auto wave = MakeWave(p, w);
    const RefWave ref{pose, 5, 2, 1.2, 0.4, 1.7, 20 * kDeg, 0.5};
    const double sag = WaveSagBoundM(w);
    EXPECT_LE(sag, 2.5e-4);
    EXPECT_GT(sag, 0);
    ExpectMatches(
        *wave, [&](const Vec3& q) { return ref.Distance(q); }, 2 * sag + 1e-7, 8);
  }
}

TEST(Obstacles, DigVolumeLiesBetweenStencilAndSoil) {
  Site site;
  site.soil.surface_z_m = 0.3;
  site.obstacles.push_back(MakeCorner(Pose::FromRpy({}, {8, 0, 0}), CornerParams{3.5, 4, 1.75, 0, 0.6}));
  site.obstacles.push_back(MakeWave(Pose::FromRpy({}, {-9, 0, 0}), WaveParams{4, 2, 1.5, 0.3, 2, 0, 0.5}));
  EXPECT_TRUE(site.InDigVolume({6, 0, -1}));
  EXPECT_TRUE(site.InDigVolume({7.99, 1.9, 0.29}));
  EXPECT_FALSE(site.InDigVolume({6, 0, 0.31}));  // above the soil
  EXPECT_FALSE(site.InDigVolume({6, 0, -1.8}));  // below the floor O1
  EXPECT_FALSE(site.InDigVolume({8.1, 0, -1}));  // behind the wall O2
  EXPECT_FALSE(site.InDigVolume({4.4, 0, -1}));  // before the floor starts
  EXPECT_FALSE(site.InDigVolume({6, 2.1, -1}));  // beside the footprint
  EXPECT_TRUE(site.InsideStencilSolid({6, 0, -1.8}));
  EXPECT_TRUE(site.InsideStencilSolid({8.3, 0, -1}));
  EXPECT_FALSE(site.InsideStencilSolid({6, 0, -1}));
  // Wave: floor at -1.5 + 0.3 sin(pi x / 1): at x = 0.5 (local) it is -1.2.
  EXPECT_TRUE(site.InDigVolume({-8.5, 0, -1.19}));
  EXPECT_FALSE(site.InDigVolume({-8.5, 0, -1.21}));
  EXPECT_TRUE(site.InsideStencilSolid({-8.5, 0, -1.21}));
  const auto b = site.DigBounds();
  EXPECT_LE(b.min.x, -9);
  EXPECT_GE(b.max.x, 8);
  EXPECT_DOUBLE_EQ(b.max.z, 0.3);
  EXPECT_LE(b.min.z, -1.8);
}

TEST(Pose, MatchesTheStepByStepRollPitchYaw) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> a(-kPi, kPi);
  for (int i = 0; i < 200; ++i) {
    const Vec3 rpy{a(rng), a(rng) / 2, a(rng)}, t{a(rng), a(rng), a(rng)}, v{a(rng), a(rng), a(rng)};
    const Pose p = Pose::FromRpy(rpy, t);
    const Vec3 w = p.ToWorld(v), want = ReferenceRotateRpy(v, rpy) + t;
    EXPECT_NEAR(Norm(w - want), 0, 1e-12);
    EXPECT_NEAR(Norm(p.ToLocal(w) - v), 0, 1e-12);
  }
  // Heading 90 deg turns +x into +y exactly.
  const Pose q = Pose::FromRpy({0, 0, kPi / 2}, {});
  const Vec3 y = q.ToWorld({1, 0, 0});
  EXPECT_EQ(y.x, 0.0);
  EXPECT_EQ(y.y, 1.0);
}

TEST(Soil, FlatAndGridSurfaces) {
  Soil flat;
  flat.surface_z_m = -0.25;
  EXPECT_DOUBLE_EQ(flat.SurfaceZ(100, -3), -0.25);
  Soil grid;
  grid.cols = 2;
  grid.rows = 2;
  grid.x0_m = 0;
  grid.y0_m = 0;
  grid.cell_m = 2;
  grid.heights_m = {1.0, 3.0,   // north row: nw, ne
                    0.0, 2.0};  // south row: sw, se
  EXPECT_DOUBLE_EQ(grid.SurfaceZ(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(grid.SurfaceZ(2, 2), 3.0);
  EXPECT_DOUBLE_EQ(grid.SurfaceZ(1, 1), 1.5);
  EXPECT_DOUBLE_EQ(grid.SurfaceZ(2, 0), 2.0);
  EXPECT_DOUBLE_EQ(grid.SurfaceZ(5, 5), 3.0);  // clamped
}

TEST(Geometry, ClosestPointFeaturesAndDegenerateTriangles) {
  using tools::site::geo::ClosestPointOnTriangle;
  using tools::site::geo::Feature;
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  EXPECT_EQ(ClosestPointOnTriangle({0.2, 0.2, 1}, a, b, c).feature, Feature::kFace);
  EXPECT_EQ(ClosestPointOnTriangle({-1, -1, 0}, a, b, c).feature, Feature::kVertexA);
  EXPECT_EQ(ClosestPointOnTriangle({0.5, -1, 0}, a, b, c).feature, Feature::kEdgeAB);
  EXPECT_EQ(ClosestPointOnTriangle({1, 1, 0}, a, b, c).feature, Feature::kEdgeBC);
  // A sliver and a point: the distance is still exact.
  const auto s = ClosestPointOnTriangle({0.5, 1, 0}, a, b, {2, 0, 0});
  EXPECT_NEAR(Norm(s.point - Vec3{0.5, 0, 0}), 0, 1e-12);
  const auto pt = ClosestPointOnTriangle({0, 0, 3}, b, b, b);
  EXPECT_NEAR(Norm(pt.point - b), 0, 1e-12);
}

}  // namespace
