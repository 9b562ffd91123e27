#include "tools/machine/coverage_checks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace tools::machine {
namespace {

// A uniform grid of sphere references for "which spheres are near p".
class SphereGrid {
 public:
  explicit SphereGrid(const std::vector<core::SphereUm>& spheres) : spheres_(spheres) {
    if (spheres.empty()) return;
    double rmax = 0;
    lo_ = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
    for (const auto& s : spheres) {
      const Vec3 c = SphereCentreM(s);
      lo_ = {std::min(lo_.x, c.x), std::min(lo_.y, c.y), std::min(lo_.z, c.z)};
      rmax = std::max(rmax, s.radius_um / kUmPerMetre);
    }
    cell_ = std::max(0.05, rmax);
    lo_ = lo_ - Vec3{rmax, rmax, rmax} * 1.01;
    for (std::uint32_t i = 0; i < spheres.size(); ++i) {
      const Vec3 c = SphereCentreM(spheres[i]);
      const double r = spheres[i].radius_um / kUmPerMetre;
      const auto a = Key(c - Vec3{r, r, r}), b = Key(c + Vec3{r, r, r});
      for (std::int64_t z = a[2]; z <= b[2]; ++z) {
        for (std::int64_t y = a[1]; y <= b[1]; ++y) {
          for (std::int64_t x = a[0]; x <= b[0]; ++x) buckets_[Hash(x, y, z)].push_back(i);
        }
      }
    }
  }

  // min over spheres of |p - c| - r (m); +inf far from every sphere.
  double Excess(const Vec3& p) const {
    double best = std::numeric_limits<double>::infinity();
    const auto k = Key(p);
    const auto it = buckets_.find(Hash(k[0], k[1], k[2]));
    if (it == buckets_.end()) return best;
    for (std::uint32_t i : it->second) {
      best = std::min(best, Norm(p - SphereCentreM(spheres_[i])) - spheres_[i].radius_um / kUmPerMetre);
    }
    return best;
  }

 private:
  std::array<std::int64_t, 3> Key(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor((p.x - lo_.x) / cell_)),
            static_cast<std::int64_t>(std::floor((p.y - lo_.y) / cell_)),
            static_cast<std::int64_t>(std::floor((p.z - lo_.z) / cell_))};
  }
  static std::uint64_t Hash(std::int64_t x, std::int64_t y, std::int64_t z) {
    return (static_cast<std::uint64_t>(x) * 73856093u) ^ (static_cast<std::uint64_t>(y) * 19349663u) ^
           (static_cast<std::uint64_t>(z) * 83492791u);
  }

  const std::vector<core::SphereUm>& spheres_;
  Vec3 lo_;
  double cell_ = 1;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> buckets_;
};

}  // namespace

Vec3 SphereCentreM(const core::SphereUm& s) {
  return Vec3{double(s.centre_um.x), double(s.centre_um.y), double(s.centre_um.z)} * (1.0 / kUmPerMetre);
}

double CoverageGap(const std::vector<core::SphereUm>& spheres, const std::vector<Vec3>& points) {
  if (points.empty()) return 0;
  if (spheres.empty()) return std::numeric_limits<double>::infinity();
  const SphereGrid grid(spheres);
  double gap = 0;
  for (const Vec3& p : points) {
    double e = grid.Excess(p);
    if (!std::isfinite(e)) {  // far from the grid: the brute-force answer
      for (const auto& s : spheres) e = std::min(e, Norm(p - SphereCentreM(s)) - s.radius_um / kUmPerMetre);
    }
    gap = std::max(gap, e);
  }
  return gap;
}

std::vector<Vec3> SampleInterior(const LinkGeometry& g, double spacing) {
  std::vector<Vec3> out;
  if (g.empty()) return out;
  const mesh::Aabb b = g.Bounds();
  const int nx = static_cast<int>((b.max.x - b.min.x) / spacing) + 1;
  const int ny = static_cast<int>((b.max.y - b.min.y) / spacing) + 1;
  const int nz = static_cast<int>((b.max.z - b.min.z) / spacing) + 1;
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const Vec3 p = b.min + Vec3{(x + 0.5) * spacing, (y + 0.5) * spacing, (z + 0.5) * spacing};
        if (g.Depth(p) > 0) out.push_back(p);
      }
    }
  }
  return out;
}

double SampledBeta(const LinkGeometry& g, const std::vector<core::SphereUm>& spheres, int directions) {
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  double beta = 0;
  for (const auto& s : spheres) {
    const Vec3 c = SphereCentreM(s);
    const double r = s.radius_um / kUmPerMetre;
    for (int i = 0; i < directions; ++i) {
      const double z = 1 - 2 * (i + 0.5) / directions;
      const double rho = std::sqrt(std::max(0.0, 1 - z * z));
      const Vec3 q = c + Vec3{rho * std::cos(golden * i), rho * std::sin(golden * i), z} * r;
      beta = std::max(beta, g.Distance(q));
    }
  }
  return beta;
}

double BetaBound(const LinkGeometry& g, const std::vector<core::SphereUm>& spheres) {
  double beta = 0;
  for (const auto& s : spheres) {
    const Vec3 c = SphereCentreM(s);
    const double r = s.radius_um / kUmPerMetre;
    const double depth = g.Depth(c);
    beta = std::max(beta, depth > 0 ? r - depth : r + g.Distance(c));
  }
  return beta;
}

std::size_t UncoveredCertificateLeaves(const CellTree& tree, const std::vector<core::SphereUm>& spheres) {
  std::vector<char> ok(tree.leaf_count(), 0);
  for (const auto& s : spheres) {
    for (std::uint32_t l : tree.Leaves(tree.CoverList(SphereCentreM(s), s.radius_um / kUmPerMetre))) ok[l] = 1;
  }
  return static_cast<std::size_t>(std::count(ok.begin(), ok.end(), 0));
}

std::size_t CertificateGaps(const LinkGeometry& g, const std::vector<core::SphereUm>& spheres, double cell_m) {
  if (g.empty()) return 0;
  const CellTree tree(g, cell_m);
  return UncoveredCertificateLeaves(tree, spheres);
}

}  // namespace tools::machine
