// Sphere models with guaranteed coverage and bounded overapproximation
// (method §2: "M lies completely inside S_M, and every surface point of M
// has a point of the surface of S_M within a bounded distance").
//
// Coverage certificate. The link's bounding box is cut into cells (an
// octree: cells of edge h at the surface, larger inside). For each cell C
// that meets the solid, a finite set K(C) of points is computed whose
// convex hull contains C ∩ solid: the cell corners that are inside, plus
// the vertices of every surface triangle clipped to the cell (curved
// primitives are first replaced by circumscribed polyhedra, which contain
// them). A ball is convex, so a ball that contains K(C) contains C ∩ solid.
// The model is accepted only when every cell has one sphere that contains
// all of its points: then every point of the solid is inside the union.
// The check is re-run on the final µm-rounded spheres.
//
// Overapproximation. Each sphere is centred inside the solid, at a point c
// of depth d(c) (distance to the outside, a lower bound for unions), with
// radius r = d(c) + accuracy. The ball B(c, d(c)) lies in the solid, so
// every point of the sphere lies within r - d(c) <= accuracy of the solid:
// β_bound = max (r - d(c)) is a rigorous upper bound on how far any sphere
// surface point reaches beyond the geometry. β_sampled measures the same
// quantity on sampled sphere surface points against the exact distance to
// the geometry (a lower estimate; the truth lies between the two).
//
// Choice of spheres: greedy set cover over the cells (each step takes the
// candidate centre that covers the most uncovered cells), then removal of
// spheres made redundant by later ones.
//
// The parts: the certificate's cells (cell_tree, triangle_clip), the checks
// of a model (coverage_checks), the choice of spheres (greedy_cover), and
// CoverLink here, which runs them in order.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/model/sphere_model.hpp"
#include "tools/machine/accuracy_regions.hpp"
#include "tools/machine/coverage_checks.hpp"
#include "tools/machine/link_geometry.hpp"

namespace tools::machine {

struct CoverOptions {
  double accuracy_m = 0.10;           // target β
  double cell_m = 0;                  // finest certificate cell edge; 0: accuracy / 2
  double candidate_m = 0;             // spacing of candidate centres; 0: accuracy / 3
  double dominance_tolerance_m = -1;  // candidates nearly inside a neighbour's ball are dropped; < 0: 5% of the spacing
  double weight_power = 3.0;          // cells weigh 1 / (candidates covering them)^power in the greedy step
  bool progress = false;              // progress lines on stderr
  std::string label;                  // names the link in progress lines and errors ("links.boom")
  std::string file;                   // the description file, for errors
  std::vector<AccuracyRegion> regions;  // parts with a finer target β (accuracy_regions.hpp)
};

struct CoverResult {
  std::vector<core::SphereUm> spheres;  // link frame, µm, radii rounded up
  double beta_bound_m = 0;              // rigorous upper bound on β over all spheres
  double beta_sampled_m = 0;            // β measured on sampled sphere surface points
  std::size_t certificate_cells = 0;
  std::size_t certificate_points = 0;
  std::size_t uncovered_cells = 0;   // cells no final sphere contains: 0 means the certificate holds
  std::size_t fallback_spheres = 0;  // cells no candidate could cover got a sphere of their own
  double coverage_gap_m = 0;         // largest distance of a sampled geometry point outside the union
  std::size_t samples = 0;           // geometry points (surface and interior) checked
  std::vector<RegionCheck> regions;  // per accuracy region: β bound and violations (0: it holds)
};

// Throws ToolError (options.file, options.label) when the geometry is too
// large for the accuracy (memory guard).
CoverResult CoverLink(const LinkGeometry& geometry, const CoverOptions& options);

// The certificate re-run on given spheres and the independent checks
// (CertificateGaps, CoverageGap, SampleInterior, SampledBeta, BetaBound) are
// in coverage_checks.hpp.

}  // namespace tools::machine
