// Accuracy regions (tools/machine/accuracy_regions.hpp): the teeth row of
// the reference bucket at 1 cm while the rest stays at 10 cm. Both promises
// are checked against geometry described independently here: every point of
// the solid is in the union, and every point of a sphere that lies in a
// region is within the region's accuracy of the solid.
#include "tools/machine/accuracy_regions.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "tools/common/mesh.hpp"
#include "tools/machine/coverage_checks.hpp"
#include "tools/machine/sphere_cover.hpp"

namespace tools::machine {
namespace {

const std::string kBucketStl = std::string(STICKSLIP_SOURCE_DIR) + "/tools/reference/machines/excavator-20t-bucket.stl";

// The reference bucket (make_bucket_stl.py): this convex (x, z) profile
// extruded over |y| <= 0.6.
const std::vector<std::pair<double, double>> kProfile = {{1.50, 0.00},  {1.38, 0.20},   {1.18, 0.40}, {0.92, 0.53},
                                                         {0.62, 0.58},  {0.33, 0.53},   {0.10, 0.40}, {-0.06, 0.20},
                                                         {-0.12, 0.00}, {-0.08, -0.14}, {0.06, -0.22}};
constexpr double kHalfWidth = 0.60;

double SegmentDistance2D(double px, double pz, double ax, double az, double bx, double bz) {
  const double ex = bx - ax, ez = bz - az;
  const double t = std::clamp(((px - ax) * ex + (pz - az) * ez) / (ex * ex + ez * ez), 0.0, 1.0);
  return std::hypot(px - ax - t * ex, pz - az - t * ez);
}

// Exact distance to the bucket prism (0 inside).
double BucketDistance(const Vec3& p) {
  bool inside = true;
  double d2 = 1e9;
  const std::size_t n = kProfile.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto [ax, az] = kProfile[i];
    const auto [bx, bz] = kProfile[(i + 1) % n];
    // Counter-clockwise in (x, z): inside is left of every edge.
    if ((bx - ax) * (p.z - az) - (bz - az) * (p.x - ax) < 0) inside = false;
    d2 = std::min(d2, SegmentDistance2D(p.x, p.z, ax, az, bx, bz));
  }
  const double in_plane = inside ? 0.0 : d2;
  const double across = std::max(std::fabs(p.y) - kHalfWidth, 0.0);
  return std::hypot(in_plane, across);
}

AccuracyRegion TeethRegion() {
  // The reference machine's: a 2 cm square bar along the teeth edge.
  return {"teeth", Part::Box({1.5, 0, 0}, {0.02, 1.22, 0.02}), 0.01};
}

LinkGeometry Bucket() {
  LinkGeometry g;
  g.Add(Part::Mesh(mesh::LoadStl(kBucketStl)));
  return g;
}

Vec3 Centre(const core::SphereUm& s) { return SphereCentreM(s); }
double Radius(const core::SphereUm& s) { return s.radius_um * 1e-6; }

bool InUnion(const std::vector<core::SphereUm>& spheres, const Vec3& p) {
  for (const auto& s : spheres) {
    if (Norm(p - Centre(s)) <= Radius(s)) return true;
  }
  return false;
}

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  return Normalized(Vec3{n(rng), n(rng), n(rng)});
}

// Farthest distance from the solid of sampled points of the spheres that
// meet the region (surface points, and points at random depths inside), and
// how many of those points lie in the region itself.
double WorstMeetingRegion(const std::vector<core::SphereUm>& spheres, const AccuracyRegion& region,
                          double (*distance)(const Vec3&), std::size_t* points_in_region) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0;
  for (const auto& s : spheres) {
    if (region.Distance(Centre(s)) > Radius(s)) continue;
    for (int k = 0; k < 4000; ++k) {
      const double depth = k % 2 == 0 ? 1.0 : std::cbrt(u(rng));
      const Vec3 p = Centre(s) + RandomUnit(rng) * (Radius(s) * depth);
      if (region.Distance(p) == 0) ++*points_in_region;
      worst = std::max(worst, distance(p));
    }
  }
  return worst;
}

CoverResult CoverBucket(bool with_region) {
  CoverOptions o;
  o.accuracy_m = 0.10;
  if (with_region) o.regions.push_back(TeethRegion());
  return CoverLink(Bucket(), o);
}

TEST(AccuracyRegionTest, TeethRowIsWithinOneCentimetreAndTheBucketStaysCovered) {
  const CoverResult r = CoverBucket(true);
  const LinkGeometry g = Bucket();
  // The link's certificate, and its β bound outside the region.
  EXPECT_EQ(r.uncovered_cells, 0u);
  EXPECT_EQ(r.coverage_gap_m, 0.0);
  EXPECT_LE(r.beta_bound_m, 0.10 + 1e-9);
  // The region's own check, on the emitted spheres.
  ASSERT_EQ(r.regions.size(), 1u);
  EXPECT_EQ(r.regions[0].name, "teeth");
  EXPECT_EQ(r.regions[0].violations, 0u);
  EXPECT_GT(r.regions[0].spheres_meeting, 10u);
  EXPECT_LE(r.regions[0].beta_bound_m, 0.01 + 1e-9);
  EXPECT_EQ(CheckRegions(g, {TeethRegion()}, r.spheres)[0].violations, 0u);
  std::printf("bucket with a 1 cm teeth row: %zu spheres, %zu meet the region, beta there <= %.4f m\n",
              r.spheres.size(), r.regions[0].spheres_meeting, r.regions[0].beta_bound_m);

  // Independently: every point of a sphere that meets the region is within 1 cm of the prism.
  std::size_t in_region = 0;
  const double worst = WorstMeetingRegion(r.spheres, TeethRegion(), BucketDistance, &in_region);
  EXPECT_GT(in_region, 1000u);
  EXPECT_LE(worst, 0.01 + 1e-6);
  EXPECT_GT(worst, 0.005);  // the spheres are as large as the region allows

  // Coverage, independently: the teeth edge, and random points of the solid.
  for (double y = -0.6; y <= 0.6 + 1e-9; y += 0.01) EXPECT_TRUE(InUnion(r.spheres, {1.5, y, 0.0})) << y;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> ux(-0.15, 1.5), uy(-0.6, 0.6), uz(-0.25, 0.6), near(1.4, 1.5);
  int inside = 0, missed = 0;
  for (int i = 0; i < 400000 && inside < 40000; ++i) {
    const Vec3 p{i % 2 == 0 ? ux(rng) : near(rng), uy(rng), uz(rng)};
    if (BucketDistance(p) > 0) continue;
    ++inside;
    if (!InUnion(r.spheres, p)) ++missed;
  }
  EXPECT_GT(inside, 20000);
  EXPECT_EQ(missed, 0);
}

TEST(AccuracyRegionTest, WithoutTheRegionTheTeethSpheresReachFarther) {
  // The check above can fail: the plain 10 cm model's spheres at the teeth
  // reach several centimetres beyond them.
  const CoverResult r = CoverBucket(false);
  std::size_t in_region = 0;
  EXPECT_GT(WorstMeetingRegion(r.spheres, TeethRegion(), BucketDistance, &in_region), 0.03);
  EXPECT_GT(CheckRegions(Bucket(), {TeethRegion()}, r.spheres)[0].violations, 0u);
  // And the region costs spheres, but few: a row along the edge.
  const CoverResult fine = CoverBucket(true);
  EXPECT_GT(fine.spheres.size(), r.spheres.size());
  EXPECT_LT(fine.spheres.size(), r.spheres.size() + 120);
}

TEST(AccuracyRegionTest, CheckFindsAGrownSphere) {
  CoverResult r = CoverBucket(true);
  const AccuracyRegion teeth = TeethRegion();
  for (auto& s : r.spheres) {
    if (teeth.Distance(Centre(s)) <= Radius(s)) {
      s.radius_um += 3000;  // 3 mm more reaches beyond the 1 cm bound somewhere
      break;
    }
  }
  const auto checks = CheckRegions(Bucket(), {teeth}, r.spheres);
  EXPECT_EQ(checks[0].violations, 1u);
  EXPECT_GT(checks[0].beta_bound_m, 0.01);
}

double CornerBoxDistance(const Vec3& p) {  // the box [-0.3, 0.3] x [-0.2, 0.2] x [-0.15, 0.15]
  const Vec3 d{std::max(std::fabs(p.x) - 0.3, 0.0), std::max(std::fabs(p.y) - 0.2, 0.0),
               std::max(std::fabs(p.z) - 0.15, 0.0)};
  return Norm(d);
}

TEST(AccuracyRegionTest, ARegionAtABoxCornerHoldsWithTwoRegions) {
  LinkGeometry g;
  g.Add(Part::Box({0, 0, 0}, {0.6, 0.4, 0.3}));
  CoverOptions o;
  o.accuracy_m = 0.05;
  o.regions.push_back({"corner", Part::Box({0.3, 0.2, 0.15}, {0.06, 0.06, 0.06}), 0.008});
  o.regions.push_back({"edge", Part::Box({-0.3, 0, -0.15}, {0.03, 0.44, 0.03}), 0.02});
  const CoverResult r = CoverLink(g, o);
  EXPECT_EQ(r.uncovered_cells, 0u);
  EXPECT_EQ(r.coverage_gap_m, 0.0);
  ASSERT_EQ(r.regions.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(o.regions[i].name);
    EXPECT_EQ(r.regions[i].violations, 0u);
    EXPECT_GT(r.regions[i].spheres_meeting, 0u);
    std::size_t in_region = 0;
    const double worst = WorstMeetingRegion(r.spheres, o.regions[i], CornerBoxDistance, &in_region);
    EXPECT_GT(in_region, 100u);
    EXPECT_LE(worst, o.regions[i].accuracy_m + 1e-6);
  }
  // The box's corners are inside.
  for (int c = 0; c < 8; ++c) {
    EXPECT_TRUE(InUnion(r.spheres, {c & 1 ? 0.3 : -0.3, c & 2 ? 0.2 : -0.2, c & 4 ? 0.15 : -0.15})) << c;
  }
}

TEST(AccuracyRegionTest, AllowedExcessIsTheLinkAccuracyFarAndTheRegionsNear) {
  const std::vector<AccuracyRegion> regions = {TeethRegion()};
  EXPECT_DOUBLE_EQ(AllowedExcessM(regions, {0.5, 0, 0.2}, 0.2, 0.1, 0), 0.1);    // far: the link's
  EXPECT_DOUBLE_EQ(AllowedExcessM(regions, {1.5, 0, 0}, 0.0, 0.1, 0), 0.01);     // in the region
  EXPECT_NEAR(AllowedExcessM(regions, {1.45, 0, 0}, 0.01, 0.1, 0), 0.03, 1e-9);  // clear of it by its distance
  EXPECT_LE(LocalCellEdgeM(regions, {1.49, 0, 0}, 0.001, 0.05), 0.005);
  EXPECT_DOUBLE_EQ(LocalCellEdgeM(regions, {0.2, 0, 0}, 0.05, 0.05), 0.05);
}

}  // namespace
}  // namespace tools::machine
