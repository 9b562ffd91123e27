// GenerateSiteMap: site geometry -> the voxel distance map of method §2.
//
// 1. Conservative rasterisation: voxel u is occupied when some obstacle
//    comes within h = ρ√3/2 (rounded up) of its centre, so every solid
//    point lies in an occupied voxel. An octree descent over each
//    obstacle's box prunes with the 1-Lipschitz distance and fills solid
//    interiors with a depth bound. Voxels whose centre is inside a solid
//    are marked as such: their code is 0 without any further query.
// 2. Exact EDT (edt.hpp) over occupied-voxel centres: E(v). Every solid
//    point q lies in an occupied u, so |c_v - q| >= E(v) - h: L = E - h is
//    a lower bound on the true distance. The EDT grid is padded beyond the
//    map wherever obstacles extend past it, far enough that solid outside
//    the padding is beyond saturation.
// 3. Refinement: voxels with L below the band get the exact distance to
//    the obstacles' primitives; the rest keep L (never an overestimate).
// 4. Quantisation with floor, minus 1 µm for rounding: code * δ <= d.
// 5. A random sample of voxels is re-checked against Site::Distance, and
//    against each obstacle's independent inside test (a mesh: the
//    solid-angle sum, not the ray count its queries use); a violation names
//    the obstacle and is never a table.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "tools/common/tool_error.hpp"
#include "tools/site/edt.hpp"
#include "tools/site/geometry.hpp"
#include "tools/site/parallel.hpp"
#include "tools/site/site.hpp"

namespace tools::site {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

constexpr double kSafetyUm = 1.0;  // absorbs floating-point rounding of the distances

struct Layout {
  core::VoxelGridGeometry g{};
  std::int64_t pad_lo[3] = {0, 0, 0};
  std::int64_t pad_hi[3] = {0, 0, 0};
  std::size_t n[3] = {0, 0, 0};  // padded dims
  double rho_m = 0;
  double delta_m = 0;
  double h_m = 0;         // bound on |point - centre| within a voxel
  double saturate_m = 0;  // distances >= this quantise to 255
  std::uint32_t cap_sq = 0;

  std::size_t MapVoxels() const { return std::size_t{g.nx} * g.ny * g.nz; }
  std::size_t PaddedVoxels() const { return n[0] * n[1] * n[2]; }
  std::size_t PaddedIndex(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return (static_cast<std::size_t>(k) * n[1] + static_cast<std::size_t>(j)) * n[0] + static_cast<std::size_t>(i);
  }
  Vec3 PaddedCentre(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return VoxelCentre(g, i - pad_lo[0], j - pad_lo[1], k - pad_lo[2]);
  }
  std::uint8_t Quantise(double d_m) const {
    const double c = std::floor((d_m * 1e6 - kSafetyUm) / g.code_step_um);
    if (!(c > 0)) return 0;  // also NaN
    return c >= 255 ? std::uint8_t{255} : static_cast<std::uint8_t>(c);
  }
};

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

// Progress lines on stderr, only once a step has run for a second.
class Progress {
 public:
  Progress(bool enabled, const char* step) : enabled_(enabled), step_(step), start_(Clock::now()), last_(start_) {}
  void Update(double fraction) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - start_).count() < 1.0) return;
    if (std::chrono::duration<double>(now - last_).count() < 1.0) return;
    last_ = now;
    std::fprintf(stderr, "site map: %s %3.0f%%\n", step_, 100 * fraction);
  }
  void Done() {
    const double s = Seconds(start_);
    if (enabled_ && s >= 1.0) std::fprintf(stderr, "site map: %s done in %.1f s\n", step_, s);
  }

 private:
  bool enabled_;
  const char* step_;
  Clock::time_point start_, last_;
};

// Occupancy values.
constexpr std::uint8_t kNearSolid = 1;     // the solid comes within h of the centre
constexpr std::uint8_t kCentreInside = 2;  // the centre is in the solid: distance 0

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

std::string Gb(double bytes) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f GB", bytes / 1e9);
  return s;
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
  // The coarsest... the finest ρ that fits: grow ρ until the estimate fits.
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

struct alignas(64) WorkerStats {
  std::size_t refined = 0;
  std::size_t violations = 0;
  double worst_slack = 0;
  double worst_violation = 0;
  Vec3 violation_at;
  double violation_distance = 0;
  std::size_t violation_obstacle = 0;
};

std::string ObstacleLabel(std::size_t o) { return "obstacles[" + std::to_string(o) + "]"; }

// The obstacle's queries contradict each other or the geometry: a mesh
// that is not one valid closed solid is the likely cause, so say what to do.
[[noreturn]] void RefuseObstacle(const Site& site, std::size_t o, const std::string& what) {
  const Obstacle& ob = *site.obstacles[o];
  std::string advice = ob.Kind() == ObstacleKind::kMesh
                           ? "check that the STL is one closed, consistently oriented solid without degenerate or "
                             "duplicated triangles (repair it in a mesh tool), or replace it by boxes and cylinders"
                           : "please report this site file: it is a bug in the generator";
  throw ToolError(site.path, ObstacleLabel(o),
                  ob.Describe() + ": " + what + "; no table written. What to do: " + advice);
}

std::string At(const Vec3& c) {
  char s[96];
  std::snprintf(s, sizeof s, "(%.4f, %.4f, %.4f)", c.x, c.y, c.z);
  return s;
}

}  // namespace

double EstimateMapBytes(const Site& site, double voxel_m) {
  return LayoutBytes(MakeLayout(site, voxel_m)) + site.data_bytes;
}

SiteMap GenerateSiteMap(const Site& site, const MapOptions& options) {
  const auto t_start = Clock::now();
  const unsigned threads = ThreadCount(options.threads);
  const double voxel_m = options.voxel_override_m > 0 ? options.voxel_override_m : site.grid.voxel_m;
  const Layout l = MakeLayout(site, voxel_m);
  CheckBudget(site, l, voxel_m, options.memory_budget_bytes);

  SiteMap out;
  out.geometry = l.g;
  out.padded_voxels = l.PaddedVoxels();
  out.peak_bytes = static_cast<std::size_t>(LayoutBytes(l) + site.data_bytes);

  // 1. Conservative rasterisation.
  auto t = Clock::now();
  std::vector<std::uint8_t> occ(l.PaddedVoxels(), 0);
  {
    Progress progress(options.progress, "rasterise");
    for (std::size_t i = 0; i < site.obstacles.size(); ++i) {
      Rasterise(l, *site.obstacles[i], occ.data(), threads);
      progress.Update(static_cast<double>(i + 1) / static_cast<double>(site.obstacles.size()));
    }
    progress.Done();
  }
  out.occupied_voxels = static_cast<std::size_t>(
      occ.size() - static_cast<std::size_t>(std::count(occ.begin(), occ.end(), std::uint8_t{0})));
  out.raster_seconds = Seconds(t);

  // 2. Exact EDT.
  t = Clock::now();
  std::vector<std::uint32_t> edt2(l.PaddedVoxels());
  {
    Progress progress(options.progress, "EDT");
    edt::SquaredEdt(occ.data(), l.n[0], l.n[1], l.n[2], l.cap_sq, edt2.data(), threads);
    progress.Done();
  }
  out.edt_seconds = Seconds(t);

  // 3./4. Refinement and quantisation.
  t = Clock::now();
  out.codes.assign(l.MapVoxels(), 0);
  std::vector<mesh::Aabb> boxes;
  for (const auto& o : site.obstacles) boxes.push_back(o->Bounds());
  const double band = options.refine_band_m < 0 ? std::numeric_limits<double>::infinity() : options.refine_band_m;
  const double delta = l.delta_m;
  std::vector<WorkerStats> stats(threads);
  const std::size_t nx = l.g.nx, ny = l.g.ny, nz = l.g.nz;
  std::atomic<std::size_t> rows_done{0};
  Progress progress(options.progress, "refine");
  ParallelFor(ny * nz, threads, [&](std::size_t row, unsigned worker) {
    WorkerStats& s = stats[worker];
    const std::int64_t j = static_cast<std::int64_t>(row % ny), k = static_cast<std::int64_t>(row / ny);
    const std::size_t first = l.PaddedIndex(l.pad_lo[0], j + l.pad_lo[1], k + l.pad_lo[2]);
    const std::uint32_t* e = edt2.data() + first;
    const std::uint8_t* inside = occ.data() + first;
    std::uint8_t* codes = out.codes.data() + row * nx;
    for (std::size_t i = 0; i < nx; ++i) {
      if (inside[i] == kCentreInside) {
        codes[i] = 0;  // exact: the centre is in a solid
        continue;
      }
      const double lower = std::max(0.0, std::sqrt(static_cast<double>(e[i])) * l.rho_m - l.h_m);
      if (lower >= l.saturate_m) {
        codes[i] = 255;
        continue;
      }
      if (!(lower < band)) {
        codes[i] = l.Quantise(lower);
        continue;
      }
      const Vec3 c = VoxelCentre(l.g, static_cast<std::int64_t>(i), j, k);
      double best = l.saturate_m;
      std::size_t nearest = 0;
      for (std::size_t o = 0; o < boxes.size(); ++o) {
        if (geo::AabbDistanceSq(boxes[o], c) >= best * best) continue;
        const double d = site.obstacles[o]->Query(c, best).distance_m;
        if (d < best) {
          best = d;
          nearest = o;
        }
      }
      ++s.refined;
      if (best < lower - 1e-6) {  // the EDT bound said farther: never a table
        ++s.violations;
        if (lower - best > s.worst_violation) {
          s.worst_violation = lower - best;
          s.violation_at = c;
          s.violation_distance = best;
          s.violation_obstacle = nearest;
        }
      }
      codes[i] = l.Quantise(best);
      s.worst_slack = std::max(s.worst_slack, std::min(best, 255 * delta) - codes[i] * delta);
    }
    const std::size_t done = ++rows_done;
    if (worker == 0) progress.Update(static_cast<double>(done) / static_cast<double>(ny * nz));
  });
  progress.Done();
  std::vector<std::uint32_t>().swap(edt2);
  std::vector<std::uint8_t>().swap(occ);
  out.refine_seconds = Seconds(t);
  for (const auto& s : stats) {
    out.refined_voxels += s.refined;
    out.worst_slack_m = std::max(out.worst_slack_m, s.worst_slack);
    if (s.violations > 0) {
      char msg[256];
      std::snprintf(msg, sizeof msg,
                    "its distance at %s is %.6f m, %.6f m less than the rasterisation bound (its inside/outside "
                    "test disagrees with its surface)",
                    At(s.violation_at).c_str(), s.violation_distance, s.worst_violation);
      RefuseObstacle(site, s.violation_obstacle, msg);
    }
  }
  out.slack_checked = out.refined_voxels;

  // 5. Independent re-check of a random sample (also covers unrefined and
  // saturated voxels).
  std::mt19937_64 rng(options.seed);
  const std::size_t samples = std::min(options.slack_samples, l.MapVoxels());
  // Independent inside tests can cost O(triangles): a budget per obstacle.
  constexpr double kInsideCheckWork = 3e7;
  std::vector<double> inside_work(site.obstacles.size(), 0.0);
  for (std::size_t s = 0; s < samples; ++s) {
    const std::size_t idx = static_cast<std::size_t>(rng() % l.MapVoxels());
    const std::int64_t i = static_cast<std::int64_t>(idx % nx), j = static_cast<std::int64_t>((idx / nx) % ny),
                       k = static_cast<std::int64_t>(idx / (nx * ny));
    const Vec3 c = VoxelCentre(l.g, i, j, k);
    const double exact = site.Distance(c);
    const double stored = out.codes[idx] * delta;
    if (stored > exact) {
      // Name the obstacle that is nearest there: its geometry disagrees with the map.
      std::size_t nearest = 0;
      double nearest_m = std::numeric_limits<double>::infinity();
      for (std::size_t o = 0; o < site.obstacles.size(); ++o) {
        const double d = site.obstacles[o]->Distance(c);
        if (d < nearest_m) {
          nearest_m = d;
          nearest = o;
        }
      }
      char msg[256];
      std::snprintf(msg, sizeof msg, "the map's code %u (%.4f m) exceeds the exact distance %.4f m at %s",
                    out.codes[idx], stored, exact, At(c).c_str());
      RefuseObstacle(site, nearest, msg);
    }
    if (out.codes[idx] > 0) {
      for (std::size_t o = 0; o < site.obstacles.size(); ++o) {
        const Obstacle& ob = *site.obstacles[o];
        if (geo::AabbDistanceSq(boxes[o], c) > 0) continue;
        const double cost = static_cast<double>(ob.InsideIndependentCost());
        if (inside_work[o] + cost > kInsideCheckWork) continue;
        inside_work[o] += cost;
        if (ob.InsideIndependent(c)) {
          char msg[256];
          std::snprintf(msg, sizeof msg,
                        "the voxel centre %s is inside it by an independent test, but the map gives it a "
                        "clearance of %.4f m",
                        At(c).c_str(), stored);
          RefuseObstacle(site, o, msg);
        }
      }
    }
    out.worst_slack_m = std::max(out.worst_slack_m, std::min(exact, 255 * delta) - stored);
  }
  out.slack_checked += samples;
  out.total_seconds = Seconds(t_start);
  return out;
}

}  // namespace tools::site
