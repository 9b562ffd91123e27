#include "tools/machine/accuracy_regions.hpp"

#include <algorithm>
#include <cmath>

#include "tools/machine/coverage_checks.hpp"

namespace tools::machine {
namespace {

// Distance between the cell [lo, lo + edge] and the box b (0 if they meet).
double BoxGap(const Vec3& lo, double edge, const mesh::Aabb& b) {
  const auto gap = [](double l, double h, double bl, double bh) { return std::max({0.0, bl - h, l - bh}); };
  const double gx = gap(lo.x, lo.x + edge, b.min.x, b.max.x);
  const double gy = gap(lo.y, lo.y + edge, b.min.y, b.max.y);
  const double gz = gap(lo.z, lo.z + edge, b.min.z, b.max.z);
  return std::sqrt(gx * gx + gy * gy + gz * gz);
}

// A sphere reaching this many cell edges from the region can still cover a
// cell of that edge there (its excess grows with the distance).
constexpr double kCellsPerClearance = 4.0;

}  // namespace

double AccuracyRegion::Distance(const Vec3& p) const { return std::max(0.0, box.SignedDistance(p)); }

double AllowedExcessM(const std::vector<AccuracyRegion>& regions, const Vec3& c, double depth_m, double link_accuracy_m,
                      double margin_m) {
  double excess = link_accuracy_m;
  for (const AccuracyRegion& r : regions) {
    const double fine = r.accuracy_m - margin_m;
    if (fine >= excess) continue;
    const double clear = r.Distance(c) - depth_m - margin_m;  // r = d + clear misses the box by margin
    excess = std::min(excess, std::max(fine, clear));
  }
  return excess;
}

double LocalCellEdgeM(const std::vector<AccuracyRegion>& regions, const Vec3& lo, double edge_m, double h_m) {
  double h = h_m;
  for (const AccuracyRegion& r : regions) {
    const double near = BoxGap(lo, edge_m, r.box.Bounds()) / kCellsPerClearance;
    h = std::min(h, std::max(r.accuracy_m / 2, near));
  }
  return h;
}

std::vector<RegionCheck> CheckRegions(const LinkGeometry& g, const std::vector<AccuracyRegion>& regions,
                                      const std::vector<core::SphereUm>& spheres) {
  std::vector<RegionCheck> out;
  for (const AccuracyRegion& r : regions) {
    RegionCheck c;
    c.name = r.name;
    c.target_m = r.accuracy_m;
    for (const core::SphereUm& s : spheres) {
      const Vec3 centre = SphereCentreM(s);
      const double radius = s.radius_um / kUmPerMetre;
      if (r.Distance(centre) > radius) continue;  // clear of the region
      const double depth = g.Depth(centre);
      const double excess = depth > 0 ? radius - depth : radius + g.Distance(centre);
      ++c.spheres_meeting;
      c.beta_bound_m = std::max(c.beta_bound_m, excess);
      if (excess > r.accuracy_m) ++c.violations;
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace tools::machine
