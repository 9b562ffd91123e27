#include "tools/site/map_layout.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "tools/common/tool_error.hpp"
#include "tools/site/geometry.hpp"
#include "tools/site/parallel.hpp"

namespace tools::site::detail {
namespace {

// Octree descent over an obstacle's voxel box, marking every voxel whose
// centre is within h of the solid.
struct Rasteriser {
  const Layout& l;
  const Obstacle& o;
  std::uint8_t* occ;

  void MarkAll(const std::int64_t lo[3], const std::int64_t hi[3], std::uint8_t value) const {
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
        std::uint8_t* row = occ + l.PaddedIndex(0, j, k);
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i) row[i] = std::max(row[i], value);
      }
  }

  void Visit(const std::int64_t lo[3], const std::int64_t hi[3]) const {
    const Vec3 a = l.PaddedCentre(lo[0], lo[1], lo[2]), b = l.PaddedCentre(hi[0], hi[1], hi[2]);
    const Vec3 c = (a + b) * 0.5;
    const double r = Norm(b - a) * 0.5 + 1e-9;  // every centre of the box is within r of c
    const Probe q = o.Query(c, r + l.h_m + 1e-6);
    if (q.distance_m > r + l.h_m) return;  // 1-Lipschitz: no centre comes within h
    if (q.depth_m >= r) {
      MarkAll(lo, hi, kCentreInside);
      return;
    }
    if (lo[0] == hi[0] && lo[1] == hi[1] && lo[2] == hi[2]) {
      MarkAll(lo, hi, q.distance_m == 0 ? kCentreInside : kNearSolid);
      return;
    }
    int axis = 0;
    for (int d = 1; d < 3; ++d) {
      if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
    }
    const std::int64_t mid = lo[axis] + (hi[axis] - lo[axis]) / 2;
    std::int64_t lo2[3] = {lo[0], lo[1], lo[2]}, hi1[3] = {hi[0], hi[1], hi[2]};
    hi1[axis] = mid;
    lo2[axis] = mid + 1;
    Visit(lo, hi1);
    Visit(lo2, hi);
  }
};

std::string Gb(double bytes) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f GB", bytes / 1e9);
  return s;
}

}  // namespace

Layout MakeLayout(const Site& site, double voxel_m) {
  Grid grid = site.grid;
  grid.voxel_m = voxel_m;
  Layout l;
  l.g = GridGeometry(grid, site.path);
  l.rho_m = l.g.voxel_um * 1e-6;
  l.delta_m = l.g.code_step_um * 1e-6;
  // A point of voxel i is at most ceil(ρ/2) µm from its centre on each axis
  // (the centre sits at floor(ρ/2)).
  l.h_m = std::sqrt(3.0) * ((l.g.voxel_um + 1) / 2) * 1e-6 + 1e-9;
  l.saturate_m = (255.0 * l.g.code_step_um + kSafetyUm + 0.5) * 1e-6;
  const double cap = std::ceil((l.saturate_m + l.h_m) / l.rho_m) + 1;
  l.cap_sq = static_cast<std::uint32_t>(std::min(cap * cap, 2.0e9));
  // Solid farther than P voxels beyond the map is beyond saturation from
  // every voxel centre (which sits >= ρ/2 inside the map).
  const std::int64_t full_pad = static_cast<std::int64_t>(std::ceil((l.saturate_m - l.rho_m / 2) / l.rho_m)) + 2;
  mesh::Aabb ob = geo::EmptyAabb();
  for (const auto& o : site.obstacles) geo::Grow(ob, o->Bounds());
  const double lo[3] = {l.g.origin_um.x * 1e-6, l.g.origin_um.y * 1e-6, l.g.origin_um.z * 1e-6};
  const std::size_t dims[3] = {l.g.nx, l.g.ny, l.g.nz};
  const double omin[3] = {ob.min.x, ob.min.y, ob.min.z}, omax[3] = {ob.max.x, ob.max.y, ob.max.z};
  for (int a = 0; a < 3; ++a) {
    const double hi = lo[a] + static_cast<double>(dims[a]) * l.rho_m;
    if (!geo::IsEmpty(ob)) {
      // Clamped in double first: an obstacle far away must not overflow
      // the conversion.
      if (omin[a] < lo[a]) {
        l.pad_lo[a] = static_cast<std::int64_t>(
            std::min(static_cast<double>(full_pad), std::ceil((lo[a] - omin[a]) / l.rho_m) + 1));
      }
      if (omax[a] > hi) {
        l.pad_hi[a] =
            static_cast<std::int64_t>(std::min(static_cast<double>(full_pad), std::ceil((omax[a] - hi) / l.rho_m) + 1));
      }
    }
    l.n[a] = dims[a] + static_cast<std::size_t>(l.pad_lo[a] + l.pad_hi[a]);
  }
  return l;
}

double LayoutBytes(const Layout& l) {
  // Occupancy (1 B) and squared EDT (4 B) over the padded grid, and the
  // codes (1 B a map voxel), all alive during refinement.
  return 5.0 * static_cast<double>(l.PaddedVoxels()) + static_cast<double>(l.MapVoxels());
}

void CheckBudget(const Site& site, const Layout& l, double voxel_m, double budget) {
  const double need = LayoutBytes(l) + site.data_bytes;
  if (need <= budget) return;
  if (site.data_bytes >= budget) {
    throw ToolError(site.path, "",
                    "the site's data files alone hold about " + Gb(site.data_bytes) +
                        " of working memory, over the memory budget of " + Gb(budget) +
                        "; simplify them or raise --memory-budget");
  }
  // The finest ρ that fits: grow ρ until the estimate fits.
  double fit = voxel_m;
  for (int i = 0; i < 2000 && EstimateMapBytes(site, fit) > budget; ++i) fit *= 1.01;
  fit = std::ceil(fit * 1e4) / 1e4;
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "ρ = %g m needs %zu voxels (%zu with padding), about %s of working memory, over the memory "
                "budget of %s; ρ >= %g m would fit",
                voxel_m, l.MapVoxels(), l.PaddedVoxels(), Gb(need).c_str(), Gb(budget).c_str(), fit);
  throw ToolError(site.path, "grid.voxel", msg);
}

void Rasterise(const Layout& l, const Obstacle& o, std::uint8_t* occ, unsigned threads) {
  const mesh::Aabb b = o.Bounds();
  std::int64_t lo[3], hi[3];
  const double bmin[3] = {b.min.x, b.min.y, b.min.z}, bmax[3] = {b.max.x, b.max.y, b.max.z};
  const double origin[3] = {l.g.origin_um.x * 1e-6, l.g.origin_um.y * 1e-6, l.g.origin_um.z * 1e-6};
  for (int a = 0; a < 3; ++a) {
    // Voxels whose centre lies within h of the bounds (padded index).
    const double first = std::floor((bmin[a] - l.h_m - origin[a]) / l.rho_m - 0.5) - 1;
    const double last = std::ceil((bmax[a] + l.h_m - origin[a]) / l.rho_m - 0.5) + 1;
    lo[a] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::max(first, -1e15)) + l.pad_lo[a]);
    hi[a] = std::min<std::int64_t>(static_cast<std::int64_t>(l.n[a]) - 1,
                                   static_cast<std::int64_t>(std::min(last, 1e15)) + l.pad_lo[a]);
    if (lo[a] > hi[a]) return;
  }
  constexpr std::int64_t kBlock = 16;
  const std::int64_t nb[3] = {(hi[0] - lo[0]) / kBlock + 1, (hi[1] - lo[1]) / kBlock + 1, (hi[2] - lo[2]) / kBlock + 1};
  const Rasteriser r{l, o, occ};
  ParallelFor(static_cast<std::size_t>(nb[0] * nb[1] * nb[2]), threads, [&](std::size_t item, unsigned) {
    const std::int64_t id = static_cast<std::int64_t>(item);
    const std::int64_t bi = id % nb[0], bj = (id / nb[0]) % nb[1], bk = id / (nb[0] * nb[1]);
    const std::int64_t blo[3] = {lo[0] + bi * kBlock, lo[1] + bj * kBlock, lo[2] + bk * kBlock};
    const std::int64_t bhi[3] = {std::min(hi[0], blo[0] + kBlock - 1), std::min(hi[1], blo[1] + kBlock - 1),
                                 std::min(hi[2], blo[2] + kBlock - 1)};
    r.Visit(blo, bhi);
  });
}

}  // namespace tools::site::detail
