// The sphere model's two promises (method §2), on every primitive kind and
// on meshes: every point of the geometry is inside the union of spheres
// (checked by the construction's certificate, and independently by random
// samples against analytic inside tests), and no sphere surface point lies
// farther than the target accuracy from the geometry (β).
#include "tools/machine/sphere_cover.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>

#include "tools/common/mesh.hpp"
#include "tools/common/rotation.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::machine {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kBucketStl = std::string(STICKSLIP_SOURCE_DIR) + "/tools/reference/machines/excavator-20t-bucket.stl";

// An independent description of one solid for the checks: inside test,
// exact distance, a box around it, and random surface points.
struct Solid {
  std::function<bool(const Vec3&)> inside;
  std::function<double(const Vec3&)> distance;  // 0 inside
  Vec3 lo, hi;
  std::function<Vec3(std::mt19937_64&)> surface_point;
};

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  return Normalized(Vec3{n(rng), n(rng), n(rng)});
}

Vec3 Sphere(const core::SphereUm& s) {
  return Vec3{double(s.centre_um.x), double(s.centre_um.y), double(s.centre_um.z)} * 1e-6;
}
double Radius(const core::SphereUm& s) { return s.radius_um * 1e-6; }

bool InUnion(const std::vector<core::SphereUm>& spheres, const Vec3& p) {
  for (const auto& s : spheres) {
    if (Norm(p - Sphere(s)) <= Radius(s)) return true;
  }
  return false;
}

// Checks both promises against the independent description; returns the
// cover for further checks.
CoverResult CheckCover(const LinkGeometry& g, const Solid& solid, double accuracy, int samples = 20000) {
  CoverOptions o;
  o.accuracy_m = accuracy;
  const CoverResult r = CoverLink(g, o);
  EXPECT_FALSE(r.spheres.empty());
  // The certificate holds on the emitted, rounded spheres.
  EXPECT_EQ(r.uncovered_cells, 0u);
  EXPECT_EQ(r.fallback_spheres, 0u);  // candidates reached every cell
  EXPECT_EQ(CertificateGaps(g, r.spheres, accuracy / 2), 0u);
  // The generator's own dense surface and interior samples.
  EXPECT_GT(r.samples, 1000u);
  EXPECT_EQ(r.coverage_gap_m, 0.0);
  // β: the rigorous bound meets the target, and the sampled value lies
  // below it; spheres are as large as allowed, so β is close to the target.
  EXPECT_LE(r.beta_bound_m, accuracy + 1e-9);
  EXPECT_LE(r.beta_sampled_m, r.beta_bound_m + 1e-9);
  EXPECT_GT(r.beta_sampled_m, 0.5 * accuracy);
  for (const auto& s : r.spheres) {
    EXPECT_GT(s.radius_um, 0);
    EXPECT_LE(s.radius_um, core::kMaxSphereRadiusUm);
  }

  std::mt19937_64 rng(12345);
  // Random interior points (rejection sampling), and random surface points.
  std::uniform_real_distribution<double> ux(solid.lo.x, solid.hi.x), uy(solid.lo.y, solid.hi.y),
      uz(solid.lo.z, solid.hi.z);
  int inside = 0, missed = 0;
  for (int i = 0; i < samples * 200 && inside < samples; ++i) {
    const Vec3 p{ux(rng), uy(rng), uz(rng)};
    if (!solid.inside(p)) continue;
    ++inside;
    if (!InUnion(r.spheres, p)) ++missed;
  }
  EXPECT_GT(inside, samples / 2);
  EXPECT_EQ(missed, 0) << "interior points outside every sphere";
  missed = 0;
  for (int i = 0; i < samples; ++i) {
    if (!InUnion(r.spheres, solid.surface_point(rng))) ++missed;
  }
  EXPECT_EQ(missed, 0) << "surface points outside every sphere";
  // β, independently: random points of every sphere's surface are within
  // the accuracy of the solid.
  double worst = 0;
  for (const auto& s : r.spheres) {
    for (int k = 0; k < 64; ++k) worst = std::max(worst, solid.distance(Sphere(s) + RandomUnit(rng) * Radius(s)));
  }
  EXPECT_LE(worst, accuracy + 1e-6);
  EXPECT_LE(worst, r.beta_bound_m + 1e-6);
  return r;
}

// A box posed with roll-pitch-yaw, described independently.
Solid BoxSolid(Vec3 centre, Vec3 size, Vec3 rpy) {
  const Vec3 h = size * 0.5;
  auto local = [=](const Vec3& p) {
    // Inverse of R = Rz Ry Rx: apply the transposed rotations in reverse.
    Vec3 q = p - centre;
    const double cy = std::cos(rpy.z), sy = std::sin(rpy.z), cp = std::cos(rpy.y), sp = std::sin(rpy.y);
    const double cr = std::cos(rpy.x), sr = std::sin(rpy.x);
    q = {cy * q.x + sy * q.y, -sy * q.x + cy * q.y, q.z};
    q = {cp * q.x - sp * q.z, q.y, sp * q.x + cp * q.z};
    q = {q.x, cr * q.y + sr * q.z, -sr * q.y + cr * q.z};
    return q;
  };
  Solid s;
  s.inside = [=](const Vec3& p) {
    const Vec3 q = local(p);
    return std::fabs(q.x) <= h.x && std::fabs(q.y) <= h.y && std::fabs(q.z) <= h.z;
  };
  s.distance = [=](const Vec3& p) {
    const Vec3 q = local(p);
    const Vec3 d{std::max(std::fabs(q.x) - h.x, 0.0), std::max(std::fabs(q.y) - h.y, 0.0),
                 std::max(std::fabs(q.z) - h.z, 0.0)};
    return Norm(d);
  };
  const double reach = Norm(h);
  s.lo = centre - Vec3{reach, reach, reach};
  s.hi = centre + Vec3{reach, reach, reach};
  s.surface_point = [=](std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    std::uniform_int_distribution<int> face(0, 5);
    const int f = face(rng);
    Vec3 q{u(rng) * h.x, u(rng) * h.y, u(rng) * h.z};
    const double side = (f & 1) ? 1.0 : -1.0;
    if (f / 2 == 0) q.x = side * h.x;
    if (f / 2 == 1) q.y = side * h.y;
    if (f / 2 == 2) q.z = side * h.z;
    // Edges and corners are where coverage is hardest: push some there.
    if (u(rng) > 0.6) q.y = (q.y > 0 ? 1 : -1) * h.y;
    if (u(rng) > 0.8) q.z = (q.z > 0 ? 1 : -1) * h.z;
    return Rot3::FromRpy(rpy).Apply(q) + centre;
  };
  return s;
}

// Cylinder or capsule around the segment a-b.
Solid RoundSolid(Vec3 a, Vec3 b, double radius, bool capsule) {
  const Vec3 axis = Normalized(b - a);
  const double len = Norm(b - a);
  Solid s;
  auto radial = [=](const Vec3& p, double& t) {
    t = Dot(p - a, axis);
    return Norm(p - a - axis * t);
  };
  s.inside = [=](const Vec3& p) {
    double t;
    const double rho = radial(p, t);
    if (capsule) return Norm(p - (a + axis * std::clamp(t, 0.0, len))) <= radius;
    return t >= 0 && t <= len && rho <= radius;
  };
  s.distance = [=](const Vec3& p) {
    double t;
    const double rho = radial(p, t);
    if (capsule) return std::max(0.0, Norm(p - (a + axis * std::clamp(t, 0.0, len))) - radius);
    const double dr = std::max(rho - radius, 0.0), dt = std::max({-t, t - len, 0.0});
    return std::hypot(dr, dt);
  };
  const double reach = radius + 1e-3;
  s.lo = Vec3{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)} - Vec3{reach, reach, reach};
  s.hi = Vec3{std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)} + Vec3{reach, reach, reach};
  const Vec3 u = Normalized(Cross(axis, std::fabs(axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
  const Vec3 v = Cross(axis, u);
  s.surface_point = [=](std::mt19937_64& rng) {
    std::uniform_real_distribution<double> w(0, 1);
    const double ang = 2 * kPi * w(rng);
    const Vec3 dir = u * std::cos(ang) + v * std::sin(ang);
    const double pick = w(rng);
    if (capsule && pick < 0.4) {  // a cap
      Vec3 d = RandomUnit(rng);
      const bool far = pick < 0.2;
      if ((Dot(d, axis) > 0) != far) d = d * -1.0;
      return (far ? b : a) + d * radius;
    }
    if (!capsule && pick < 0.3) {  // a flat end, rim included
      const double rho = radius * std::sqrt(std::min(1.0, w(rng) * 1.3));
      return (pick < 0.15 ? a : b) + dir * rho;
    }
    return a + axis * (len * w(rng)) + dir * radius;
  };
  return s;
}

Solid MeshSolid(const mesh::Mesh& m) {
  Solid s;
  auto dist_surface = [m](const Vec3& p) {
    double d = 1e300;
    for (const auto& t : m.triangles) d = std::min(d, mesh::PointTriangleDistance(p, t));
    return d;
  };
  // Winding number: independent of the pseudo-normal test the generator uses.
  s.inside = [m](const Vec3& p) { return mesh::PointInsideClosedMesh(m, p); };
  s.distance = [m, dist_surface](const Vec3& p) { return mesh::PointInsideClosedMesh(m, p) ? 0.0 : dist_surface(p); };
  const mesh::Aabb b = mesh::Bounds(m);
  s.lo = b.min;
  s.hi = b.max;
  s.surface_point = [m](std::mt19937_64& rng) {
    std::uniform_int_distribution<std::size_t> pick(0, m.triangles.size() - 1);
    std::uniform_real_distribution<double> w(0, 1);
    const auto& t = m.triangles[pick(rng)];
    double b1 = w(rng), b2 = w(rng);
    if (b1 + b2 > 1) {
      b1 = 1 - b1;
      b2 = 1 - b2;
    }
    return t.a + (t.b - t.a) * b1 + (t.c - t.a) * b2;
  };
  return s;
}

// An L-shaped prism: a non-convex closed mesh.
mesh::Mesh LPrism(double s) {
  const std::vector<Vec3> poly = {{0, 0, 0}, {2 * s, 0, 0}, {2 * s, s, 0}, {s, s, 0}, {s, 2 * s, 0}, {0, 2 * s, 0}};
  const Vec3 k{0.5 * s, 0.5 * s, 0};
  mesh::Mesh m;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec3 a = poly[i], b = poly[(i + 1) % poly.size()];
    const Vec3 a0{a.x, a.y, -0.2}, b0{b.x, b.y, -0.2}, a1{a.x, a.y, 0.3}, b1{b.x, b.y, 0.3};
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({Vec3{k.x, k.y, 0.3}, a1, b1});
    m.triangles.push_back({Vec3{k.x, k.y, -0.2}, b0, a0});
  }
  return m;
}

TEST(SphereCoverTest, PosedBox) {
  const Vec3 c{0.3, -0.2, 0.5}, size{1.1, 0.5, 0.35}, rpy{0.3, -0.5, 1.1};
  LinkGeometry g;
  g.Add(Part::Box(c, size, rpy));
  CheckCover(g, BoxSolid(c, size, rpy), 0.10);
}

TEST(SphereCoverTest, AxisAlignedBoxAtFinerAccuracy) {
  const Vec3 c{0, 0, 0}, size{0.6, 0.4, 0.3};
  LinkGeometry g;
  g.Add(Part::Box(c, size));
  CheckCover(g, BoxSolid(c, size, {}), 0.05);
}

TEST(SphereCoverTest, ObliqueCylinder) {
  const Vec3 a{-0.4, 0.1, 0.2}, b{0.5, -0.3, 0.6};
  LinkGeometry g;
  g.Add(Part::Cylinder(a, b, 0.3));
  CheckCover(g, RoundSolid(a, b, 0.3, false), 0.10);
}

TEST(SphereCoverTest, Sphere) {
  LinkGeometry g;
  g.Add(Part::Sphere({0.1, 0.2, -0.3}, 0.45));
  Solid s = RoundSolid({0.1, 0.2, -0.3}, {0.1, 0.2, -0.3 + 1e-12}, 0.45, true);
  CheckCover(g, s, 0.10);
}

TEST(SphereCoverTest, ObliqueCapsule) {
  const Vec3 a{0, 0, 0}, b{0.8, 0.4, -0.3};
  LinkGeometry g;
  g.Add(Part::Capsule(a, b, 0.2));
  CheckCover(g, RoundSolid(a, b, 0.2, true), 0.10);
}

TEST(SphereCoverTest, NonConvexMesh) {
  const mesh::Mesh m = LPrism(0.6);
  mesh::RequireClosed(m, "L");
  LinkGeometry g;
  g.Add(Part::Mesh(m));
  CheckCover(g, MeshSolid(m), 0.10);
}

TEST(SphereCoverTest, ReferenceBucketMesh) {
  const mesh::Mesh m = mesh::LoadStl(kBucketStl);
  LinkGeometry g;
  g.Add(Part::Mesh(m));
  const CoverResult r = CheckCover(g, MeshSolid(m), 0.10, 8000);
  // The teeth edge, which slides along the stencil, is inside the model.
  for (double y = -0.6; y <= 0.6 + 1e-9; y += 0.05) EXPECT_TRUE(InUnion(r.spheres, {1.5, y, 0.0})) << y;
}

TEST(SphereCoverTest, ThinPlateBelowTheCandidateSpacing) {
  // 8 mm thick: thinner than the candidate lattice, so coverage relies on
  // the surface-cell candidates.
  const Vec3 c{0, 0, 0.013}, size{0.5, 0.4, 0.008};
  LinkGeometry g;
  g.Add(Part::Box(c, size));
  CheckCover(g, BoxSolid(c, size, {}), 0.10);
}

TEST(SphereCoverTest, UnionOfOverlappingParts) {
  LinkGeometry g;
  g.Add(Part::Box({0, 0, 0}, {0.8, 0.4, 0.4}));
  g.Add(Part::Cylinder({0.4, -0.2, 0}, {0.4, 0.2, 0}, 0.3));
  const Solid box = BoxSolid({0, 0, 0}, {0.8, 0.4, 0.4}, {});
  const Solid cyl = RoundSolid({0.4, -0.2, 0}, {0.4, 0.2, 0}, 0.3, false);
  Solid both;
  both.inside = [=](const Vec3& p) { return box.inside(p) || cyl.inside(p); };
  both.distance = [=](const Vec3& p) { return std::min(box.distance(p), cyl.distance(p)); };
  both.lo = {-0.7, -0.7, -0.7};
  both.hi = {0.8, 0.7, 0.7};
  both.surface_point = [=](std::mt19937_64& rng) {
    return std::uniform_int_distribution<int>(0, 1)(rng) ? box.surface_point(rng) : cyl.surface_point(rng);
  };
  CheckCover(g, both, 0.10);
}

TEST(SphereCoverTest, CertificateDetectsEveryMissingSphereAndShrinking) {
  const Vec3 c{0, 0, 0}, size{0.5, 0.3, 0.25};
  LinkGeometry g;
  g.Add(Part::Box(c, size, {0.2, 0.1, 0}));
  CoverOptions o;
  o.accuracy_m = 0.10;
  const CoverResult r = CoverLink(g, o);
  ASSERT_EQ(CertificateGaps(g, r.spheres, 0.05), 0u);
  // Redundant spheres were removed, so each one is needed.
  for (std::size_t i = 0; i < r.spheres.size(); ++i) {
    std::vector<core::SphereUm> fewer = r.spheres;
    fewer.erase(fewer.begin() + static_cast<std::ptrdiff_t>(i));
    EXPECT_GT(CertificateGaps(g, fewer, 0.05), 0u) << "sphere " << i;
  }
  std::vector<core::SphereUm> shrunk = r.spheres;
  for (auto& s : shrunk) s.radius_um -= 5000;
  EXPECT_GT(CertificateGaps(g, shrunk, 0.05), 0u);
  // The sampling check sees the shrinking too.
  std::vector<Vec3> pts = g.SampleSurface(0.01);
  EXPECT_GT(CoverageGap(shrunk, pts), 0.0);
  EXPECT_EQ(CoverageGap(r.spheres, pts), 0.0);
}

TEST(SphereCoverTest, CoarserAccuracyNeedsFewerSpheres) {
  LinkGeometry g;
  g.Add(Part::Box({0, 0, 0}, {1.0, 0.6, 0.5}));
  CoverOptions fine, coarse;
  fine.accuracy_m = 0.08;
  coarse.accuracy_m = 0.20;
  const CoverResult a = CoverLink(g, fine), b = CoverLink(g, coarse);
  EXPECT_LT(b.spheres.size(), a.spheres.size());
  EXPECT_LE(b.beta_bound_m, 0.20 + 1e-9);
  EXPECT_GT(b.beta_bound_m, 0.08);
}

TEST(SphereCoverTest, BetaBoundIsAnUpperBoundOfSampledBeta) {
  // Hand-made spheres: one centred in a box with a radius 0.3 over its
  // depth, one centred outside.
  LinkGeometry g;
  g.Add(Part::Box({0, 0, 0}, {1, 1, 1}));
  const std::vector<core::SphereUm> spheres = {{{0, 0, 0}, 800000}, {{0, 0, 700000}, 100000}};
  // Bound: max(0.8 - 0.5, 0.1 + 0.2) = 0.3.
  EXPECT_NEAR(BetaBound(g, spheres), 0.3, 1e-9);
  const double sampled = SampledBeta(g, spheres, 2000);
  EXPECT_LE(sampled, 0.3 + 1e-9);
  EXPECT_GT(sampled, 0.29);  // the poles of the first sphere reach 0.3 beyond the faces
}

TEST(SphereCoverTest, OversizedGeometryIsRefusedNotCrashed) {
  LinkGeometry g;
  g.Add(Part::Box({0, 0, 0}, {40, 40, 40}));
  CoverOptions o;
  o.accuracy_m = 0.02;
  o.label = "links.house";
  o.file = "big.json";
  try {
    CoverLink(g, o);
    FAIL() << "expected a ToolError";
  } catch (const ToolError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("big.json: links.house"), std::string::npos) << msg;
    EXPECT_NE(msg.find("coarser accuracy"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace tools::machine
