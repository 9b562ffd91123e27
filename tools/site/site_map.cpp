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
//
// The layout, its memory budget and the rasterisation of one obstacle
// (step 1) live in map_layout.cpp.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "tools/common/tool_error.hpp"
#include "tools/site/edt.hpp"
#include "tools/site/fine_bricks.hpp"
#include "tools/site/geometry.hpp"
#include "tools/site/map_layout.hpp"
#include "tools/site/parallel.hpp"
#include "tools/site/site.hpp"

namespace tools::site {
namespace {

using detail::kCentreInside;
using detail::Layout;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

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

// 1. Conservative rasterisation of every obstacle: the occupancy over the
// padded grid.
std::vector<std::uint8_t> RasteriseObstacles(const Site& site, const Layout& l, bool show_progress, unsigned threads) {
  std::vector<std::uint8_t> occ(l.PaddedVoxels(), 0);
  Progress progress(show_progress, "rasterise");
  for (std::size_t i = 0; i < site.obstacles.size(); ++i) {
    detail::Rasterise(l, *site.obstacles[i], occ.data(), threads);
    progress.Update(static_cast<double>(i + 1) / static_cast<double>(site.obstacles.size()));
  }
  progress.Done();
  return occ;
}

std::size_t OccupiedVoxels(const std::vector<std::uint8_t>& occ) {
  return static_cast<std::size_t>(occ.size() -
                                  static_cast<std::size_t>(std::count(occ.begin(), occ.end(), std::uint8_t{0})));
}

// 2. Exact squared EDT over the occupied voxels' centres, in voxels².
std::vector<std::uint32_t> SquaredDistances(const Layout& l, const std::vector<std::uint8_t>& occ, bool show_progress,
                                            unsigned threads) {
  std::vector<std::uint32_t> edt2(l.PaddedVoxels());
  Progress progress(show_progress, "EDT");
  edt::SquaredEdt(occ.data(), l.n[0], l.n[1], l.n[2], l.cap_sq, edt2.data(), threads);
  progress.Done();
  return edt2;
}

std::vector<mesh::Aabb> ObstacleBounds(const Site& site) {
  std::vector<mesh::Aabb> boxes;
  for (const auto& o : site.obstacles) boxes.push_back(o->Bounds());
  return boxes;
}

// What refining a row reads.
struct RefineInputs {
  const Site& site;
  const Layout& l;
  const std::vector<mesh::Aabb>& boxes;
  const std::uint8_t* occ;    // padded grid
  const std::uint32_t* edt2;  // padded grid
  double band;                // refine voxels whose lower bound is below this
};

// 3./4. The code of voxel centre c from the exact distance to the
// obstacles' primitives (up to saturation); a distance below the EDT's
// lower bound is recorded as a violation.
std::uint8_t RefinedCode(const RefineInputs& in, const Vec3& c, double lower, WorkerStats& s) {
  const Layout& l = in.l;
  double best = l.saturate_m;
  std::size_t nearest = 0;
  for (std::size_t o = 0; o < in.boxes.size(); ++o) {
    if (geo::AabbDistanceSq(in.boxes[o], c) >= best * best) continue;
    const double d = in.site.obstacles[o]->Query(c, best).distance_m;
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
  const std::uint8_t code = l.Quantise(best);
  s.worst_slack = std::max(s.worst_slack, std::min(best, 255 * l.delta_m) - code * l.delta_m);
  return code;
}

// 3./4. Codes of map row `row` (x fastest): 0 for a centre in a solid, the
// quantised lower bound where it saturates or is outside the band, else
// the refined distance.
void RefineRow(const RefineInputs& in, std::size_t row, std::uint8_t* codes, WorkerStats& s) {
  const Layout& l = in.l;
  const std::size_t nx = l.g.nx, ny = l.g.ny;
  const std::int64_t j = static_cast<std::int64_t>(row % ny), k = static_cast<std::int64_t>(row / ny);
  const std::size_t first = l.PaddedIndex(l.pad_lo[0], j + l.pad_lo[1], k + l.pad_lo[2]);
  const std::uint32_t* e = in.edt2 + first;
  const std::uint8_t* inside = in.occ + first;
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
    if (!(lower < in.band)) {
      codes[i] = l.Quantise(lower);
      continue;
    }
    codes[i] = RefinedCode(in, VoxelCentre(l.g, static_cast<std::int64_t>(i), j, k), lower, s);
  }
}

// 3./4. Refinement and quantisation of every map voxel into codes.
std::vector<WorkerStats> RefineCodes(const RefineInputs& in, bool show_progress, unsigned threads,
                                     std::vector<std::uint8_t>& codes) {
  const Layout& l = in.l;
  codes.assign(l.MapVoxels(), 0);
  std::vector<WorkerStats> stats(threads);
  const std::size_t nx = l.g.nx, ny = l.g.ny, nz = l.g.nz;
  std::atomic<std::size_t> rows_done{0};
  Progress progress(show_progress, "refine");
  ParallelFor(ny * nz, threads, [&](std::size_t row, unsigned worker) {
    RefineRow(in, row, codes.data() + row * nx, stats[worker]);
    const std::size_t done = ++rows_done;
    if (worker == 0) progress.Update(static_cast<double>(done) / static_cast<double>(ny * nz));
  });
  progress.Done();
  return stats;
}

// Sums the workers' statistics into out, refusing the first obstacle whose
// distance undercut the rasterisation bound.
void AddRefineStats(const Site& site, const std::vector<WorkerStats>& stats, SiteMap& out) {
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
}

// 5. The stored code overestimates the exact distance at c: names the
// obstacle that is nearest there, as its geometry disagrees with the map.
[[noreturn]] void RefuseOverestimate(const Site& site, const Vec3& c, std::uint8_t code, double stored, double exact) {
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
  std::snprintf(msg, sizeof msg, "the map's code %u (%.4f m) exceeds the exact distance %.4f m at %s", code, stored,
                exact, At(c).c_str());
  RefuseObstacle(site, nearest, msg);
}

// 5. A centre with a clearance must be outside every obstacle by its
// independent inside test. Those tests can cost O(triangles): a budget of
// work per obstacle, spent in inside_work.
void CheckOutsideIndependently(const Site& site, const std::vector<mesh::Aabb>& boxes, const Vec3& c, double stored,
                               std::vector<double>& inside_work) {
  constexpr double kInsideCheckWork = 3e7;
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

// 5. Independent re-check of a random sample (also covers unrefined and
// saturated voxels).
void RecheckSamples(const Site& site, const Layout& l, const std::vector<mesh::Aabb>& boxes, const MapOptions& options,
                    SiteMap& out) {
  const std::size_t nx = l.g.nx, ny = l.g.ny;
  const double delta = l.delta_m;
  std::mt19937_64 rng(options.seed);
  const std::size_t samples = std::min(options.slack_samples, l.MapVoxels());
  std::vector<double> inside_work(site.obstacles.size(), 0.0);
  for (std::size_t s = 0; s < samples; ++s) {
    const std::size_t idx = static_cast<std::size_t>(rng() % l.MapVoxels());
    const std::int64_t i = static_cast<std::int64_t>(idx % nx), j = static_cast<std::int64_t>((idx / nx) % ny),
                       k = static_cast<std::int64_t>(idx / (nx * ny));
    const Vec3 c = VoxelCentre(l.g, i, j, k);
    const double exact = site.Distance(c);
    const double stored = out.codes[idx] * delta;
    if (stored > exact) RefuseOverestimate(site, c, out.codes[idx], stored, exact);
    if (out.codes[idx] > 0) CheckOutsideIndependently(site, boxes, c, stored, inside_work);
    out.worst_slack_m = std::max(out.worst_slack_m, std::min(exact, 255 * delta) - stored);
  }
  out.slack_checked += samples;
}

}  // namespace

double EstimateMapBytes(const Site& site, double voxel_m) {
  return detail::LayoutBytes(detail::MakeLayout(site, voxel_m)) + site.data_bytes;
}

SiteMap GenerateSiteMap(const Site& site, const MapOptions& options) {
  const auto t_start = Clock::now();
  const unsigned threads = ThreadCount(options.threads);
  const double voxel_m = options.voxel_override_m > 0 ? options.voxel_override_m : site.grid.voxel_m;
  const Layout l = detail::MakeLayout(site, voxel_m);
  detail::CheckBudget(site, l, voxel_m, options.memory_budget_bytes);

  SiteMap out;
  out.geometry = l.g;
  out.padded_voxels = l.PaddedVoxels();
  out.peak_bytes = static_cast<std::size_t>(detail::LayoutBytes(l) + site.data_bytes);

  auto t = Clock::now();
  std::vector<std::uint8_t> occ = RasteriseObstacles(site, l, options.progress, threads);
  out.occupied_voxels = OccupiedVoxels(occ);
  out.raster_seconds = Seconds(t);

  t = Clock::now();
  std::vector<std::uint32_t> edt2 = SquaredDistances(l, occ, options.progress, threads);
  out.edt_seconds = Seconds(t);

  t = Clock::now();
  const std::vector<mesh::Aabb> boxes = ObstacleBounds(site);
  const double band = options.refine_band_m < 0 ? std::numeric_limits<double>::infinity() : options.refine_band_m;
  const RefineInputs in{site, l, boxes, occ.data(), edt2.data(), band};
  const std::vector<WorkerStats> stats = RefineCodes(in, options.progress, threads, out.codes);
  std::vector<std::uint32_t>().swap(edt2);
  std::vector<std::uint8_t>().swap(occ);
  out.refine_seconds = Seconds(t);
  AddRefineStats(site, stats, out);
  out.slack_checked = out.refined_voxels;

  RecheckSamples(site, l, boxes, options, out);
  t = Clock::now();
  // A benchmark's ρ override keeps the coarse map alone: ρ_f need not divide it.
  if (options.voxel_override_m <= 0) detail::GenerateBricks(site, out.codes, threads, out);
  out.bricks_seconds = Seconds(t);
  out.total_seconds = Seconds(t_start);
  return out;
}

}  // namespace tools::site
