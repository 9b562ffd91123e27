// How precisely the dig followed the stencil (the paper's claim that crude
// commands cut precise shapes, made quantitative): the soil left above the
// stencil where the bucket cut, and the teeth's exact offset from the
// stencil while sliding. Both are compared with the clearance budget
// k + ρ√3 + δ + β, the most the conservative estimate can hold the bucket
// back (core/clearance/clearance.hpp).
#pragma once

#include <cstddef>

#include "tools/sim/run_trace.hpp"
#include "tools/sim/soil.hpp"
#include "tools/site/site.hpp"

namespace tools::sim {

struct ShapeMetrics {
  double tolerance_m = 0;      // k + ρ√3 + δ + β
  std::size_t cut_cells = 0;   // dig-footprint cells lowered by more than 1 cm
  double residual_mean_m = 0;  // soil left above the stencil in those cells
  double residual_median_m = 0;
  double residual_p90_m = 0;
  double residual_max_m = 0;
  std::size_t contact_samples = 0;  // cycles sliding on the stencil
  double contact_offset_min_m = 0;  // exact distance teeth -> stencil while sliding
  double contact_offset_mean_m = 0;
  double contact_offset_max_m = 0;
  double contact_offset_p90_m = 0;
  double contact_offset_median_m = 0;
  // The dug surface is within the clearance budget of the stencil in the
  // typical cut cell (median). The p90 and max residuals include the cells
  // at the edges of a lane that the bucket only grazed, and the teeth's
  // offset while sliding includes geometry (sliding down a wall, the
  // bucket's front meets the wall, not its teeth): both are reported, not
  // judged.
  bool WithinTolerance() const { return cut_cells > 0 && residual_median_m <= tolerance_m; }
};

ShapeMetrics ComputeShapeMetrics(const RunTrace& trace, const site::Site& site, const SoilModel& soil);

}  // namespace tools::sim
