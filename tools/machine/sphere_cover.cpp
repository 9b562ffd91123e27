#include "tools/machine/sphere_cover.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "tools/common/tool_error.hpp"
#include "tools/machine/cell_tree.hpp"
#include "tools/machine/greedy_cover.hpp"

namespace tools::machine {
namespace {

// Rounding budget: the centre moves <= 0.87 µm and the radius grows by
// <= 3 µm; aiming this much below the target keeps β_bound <= target.
constexpr double kRoundingBudgetM = 5e-6;
// Memory guards (a few hundred bytes per surface cell, 9 per lattice point).
constexpr double kMaxSurfaceCells = 4e6;
constexpr double kMaxLatticePoints = 4e7;

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

void Progress(const CoverOptions& o, const char* fmt, double a, double b = 0, double c = 0) {
  if (!o.progress) return;
  std::fprintf(stderr, "  %s: ", o.label.c_str());
  std::fprintf(stderr, fmt, a, b, c);
  std::fprintf(stderr, "\n");
}

// Refuses sizes that would exhaust memory rather than crash: the cell count
// grows with surface / h^2, the candidate lattice with volume / s^3.
void RefuseOversizedGeometry(const LinkGeometry& g, const CoverOptions& o, double h, double spacing) {
  double area = 0;
  for (const Part& p : g.parts()) area += p.SurfaceArea();
  const mesh::Aabb b = g.Bounds();
  const Vec3 e = b.max - b.min;
  const double surface_cells = area / (h * h);
  const double lattice = (e.x / spacing + 1) * (e.y / spacing + 1) * (e.z / spacing + 1);
  if (surface_cells > kMaxSurfaceCells || lattice > kMaxLatticePoints) {
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "geometry of %.1f m^2 surface in a %.1f x %.1f x %.1f m box at %.3f m accuracy would need about "
                  "%.3g cells and %.3g candidate points (limits %.3g and %.3g); use a coarser accuracy",
                  area, e.x, e.y, e.z, o.accuracy_m, surface_cells, lattice, kMaxSurfaceCells, kMaxLatticePoints);
    throw ToolError(o.file, o.label, msg);
  }
}

// The finer lattices and cells around accuracy regions: at most about
// (grown box / spacing)^3 points per level, and the link's surface inside the
// grown box at the region's cell edge.
void RefuseOversizedRegions(const LinkGeometry& g, const CoverOptions& o, double spacing) {
  double area = 0;
  for (const Part& p : g.parts()) area += p.SurfaceArea();
  for (const AccuracyRegion& r : o.regions) {
    if (r.accuracy_m >= o.accuracy_m) continue;
    double lattice = 0;
    const mesh::Aabb rb = r.box.Bounds();
    for (double s = r.accuracy_m / 6; s < spacing * 0.999; s *= 3) {
      const Vec3 e = rb.max - rb.min + Vec3{24 * s, 24 * s, 24 * s};
      lattice += (e.x / s + 1) * (e.y / s + 1) * (e.z / s + 1);
    }
    const Vec3 e = rb.max - rb.min + Vec3{2 * o.accuracy_m, 2 * o.accuracy_m, 2 * o.accuracy_m};
    const double near_area = std::min(area, 2 * (e.x * e.y + e.y * e.z + e.z * e.x));
    const double cells = near_area / (r.accuracy_m * r.accuracy_m / 4);
    if (cells > kMaxSurfaceCells || lattice > kMaxLatticePoints) {
      char msg[256];
      std::snprintf(msg, sizeof msg,
                    "accuracy region \"%s\" (%.3f m) would need about %.3g cells and %.3g candidate points "
                    "(limits %.3g and %.3g); use a smaller box or a coarser accuracy",
                    r.name.c_str(), r.accuracy_m, cells, lattice, kMaxSurfaceCells, kMaxLatticePoints);
      throw ToolError(o.file, o.label, msg);
    }
  }
}

// β and the independent coverage check on dense samples of the true
// surface and interior.
void Measure(const LinkGeometry& g, double h, double accuracy, CoverResult& result) {
  result.beta_bound_m = BetaBound(g, result.spheres);
  result.beta_sampled_m = SampledBeta(g, result.spheres, 256);
  std::vector<Vec3> samples = g.SampleSurface(std::min(h / 2, accuracy / 8));
  const std::vector<Vec3> inside = SampleInterior(g, h);
  samples.insert(samples.end(), inside.begin(), inside.end());
  result.samples = samples.size();
  result.coverage_gap_m = CoverageGap(result.spheres, samples);
}

}  // namespace

CoverResult CoverLink(const LinkGeometry& g, const CoverOptions& o) {
  CoverResult result;
  if (g.empty()) return result;
  const double accuracy = o.accuracy_m;
  const double h = o.cell_m > 0 ? o.cell_m : accuracy / 2;
  const double spacing = o.candidate_m > 0 ? o.candidate_m : accuracy / 3;
  RefuseOversizedGeometry(g, o, h, spacing);
  RefuseOversizedRegions(g, o, spacing);

  const auto t0 = Clock::now();
  CellTree tree(g, h, o.regions);
  result.certificate_cells = tree.leaf_count();
  result.certificate_points = tree.point_count();
  Progress(o, "%.2f s: %.0f certificate cells", Seconds(t0), double(tree.leaf_count()));

  const double tol = o.dominance_tolerance_m >= 0 ? o.dominance_tolerance_m : 0.05 * spacing;
  const std::vector<Candidate> cands =
      CandidateCentres(g, tree, spacing, accuracy - kRoundingBudgetM, tol, o.regions, kRoundingBudgetM);
  Progress(o, "%.2f s: %.0f candidate centres", Seconds(t0), double(cands.size()));

  // Weights from how many candidates cover each cell.
  CoverLists lists = ListCovers(tree, cands);
  tree.SetWeights(lists, o.weight_power);
  Progress(o, "%.2f s: candidate covers listed", Seconds(t0));

  Selection chosen = GreedySelect(tree, cands, lists);
  Progress(o, "%.2f s: greedy chose %.0f spheres", Seconds(t0), double(chosen.spheres.size()));
  result.fallback_spheres = AddFallbackSpheres(tree, chosen, lists);
  PruneRedundant(tree, lists, chosen);

  // Round to µm (outwards) and re-check the certificate on what is emitted.
  for (const Candidate& c : chosen.spheres) result.spheres.push_back(RoundOutwards(c.c, c.r));
  result.uncovered_cells = UncoveredCertificateLeaves(tree, result.spheres);
  result.regions = CheckRegions(g, o.regions, result.spheres);
  Progress(o, "%.2f s: pruned and certified", Seconds(t0));

  Measure(g, h, accuracy, result);
  Progress(o, "%.2f s: %.0f spheres, beta <= %.4f m", Seconds(t0), double(result.spheres.size()), result.beta_bound_m);
  return result;
}

}  // namespace tools::machine
