// What a dig achieved, measured (docs/simulation.md, "Metrics"): soil volumes against
// the stencil from the initial and final heightfields, and per-run figures
// from the trace: clearance minima per link (the controller's voxel estimate
// and the exact geometry), time in slippery contact, outcomes, filter work,
// and how close the teeth came to the stencil.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/model/sphere_model.hpp"
#include "tools/sim/run_trace.hpp"
#include "tools/sim/soil.hpp"
#include "tools/site/site.hpp"

namespace tools::sim {

struct MetricsOptions {
  // Column sampling step for the volume beyond the stencil and the target
  // volume removed; transitions are then refined by bisection to 1 µm.
  double z_step_m = 0.01;
  // The same for the initial target volume (every cell under the stencils).
  double target_z_step_m = 0.02;
  // "Nothing beyond the stencil" passes when beyond_m3 <= this depth × the
  // cut area: a film covering the model's interpolation between cycles.
  double beyond_tolerance_depth_m = 0.001;
  // Exact clearances are evaluated every N samples, plus the first, the last
  // and the samples where each link's telemetry clearance was lowest.
  std::size_t clearance_every_cycles = 10;
  // The teeth's signed distance to the stencil, every N samples.
  std::size_t penetration_every_cycles = 1;
};

struct SoilVolumes {
  double cell_m = 0;
  double removed_m3 = 0;   // all soil removed
  double cut_area_m2 = 0;  // cells lowered by more than 1 µm
  double max_cut_depth_m = 0;
  bool has_stencil = false;
  double beyond_m3 = 0;  // removed soil that was inside the stencil solid
  double beyond_tolerance_m3 = 0;
  double beyond_max_depth_m = 0;  // deepest cut into the solid of any cell column
  std::size_t beyond_cells = 0;   // cells with any removal inside the solid
  double target_m3 = 0;           // soil initially inside the stencils' dig volume
  double target_removed_m3 = 0;   // of which removed
  double target_fraction = 0;     // target_removed / target (0 when no target)
};

struct LinkClearance {
  std::string name;
  core::LinkMode mode = core::LinkMode::kSticky;
  double telemetry_min_m = 0;  // min of the controller's voxel estimate f_m
  std::size_t telemetry_min_sample = 0;
  double true_min_m = 0;  // min over checked samples of exact distance - radius
  std::size_t true_min_sample = 0;
  bool has_spheres = false;
};

struct RunMetrics {
  std::size_t cycles = 0;
  double period_s = 0;
  double duration_s = 0;
  double k_m = 0;
  std::vector<LinkClearance> links;
  std::size_t clearance_samples_checked = 0;
  // Minima over the sticky links (+inf when there is none).
  double sticky_min_telemetry_m = 0;
  double sticky_min_true_m = 0;
  std::size_t slippery_contact_cycles = 0;  // outcome kSlid or bucket contact spheres > 0
  double slippery_contact_s = 0;
  std::map<std::string, std::size_t> outcome_cycles;  // by core::FilterOutcomeName
  std::map<std::string, std::size_t> status_cycles;   // by core::CycleStatusName
  std::uint32_t max_voxel_reads = 0;
  double mean_voxel_reads = 0;
  // Signed distance of the teeth into the stencil solid, max over the run:
  // < 0 outside (minus the distance), > 0 inside (an estimate of the depth).
  // nullopt when the site has no stencil.
  std::optional<double> max_teeth_penetration_m;
  std::size_t max_teeth_penetration_sample = 0;
};

struct DigMetrics {
  std::string scenario_name;
  SoilVolumes soil;
  RunMetrics run;

  bool BeyondWithinTolerance() const { return soil.beyond_m3 <= soil.beyond_tolerance_m3; }
  // Every sticky link's exact minimum clearance >= k: the sticky guarantee.
  bool StickyClearOfK() const { return run.sticky_min_true_m >= run.k_m; }
};

// Volumes from the initial and final soil. Throws ToolError for bad options.
SoilVolumes ComputeSoilVolumes(const SoilModel& soil, const site::Site& site, const MetricsOptions& options = {});

// Per-run figures from the trace. Throws ToolError for an invalid trace.
RunMetrics ComputeRunMetrics(const RunTrace& trace, const site::Site& site, const MetricsOptions& options = {});

// Both; `soil` must already have been cut along `trace`.
DigMetrics ComputeDigMetrics(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                             const MetricsOptions& options = {});

// The signed distance of p into the stencils' solid (see RunMetrics); nullopt
// without stencils. Inside, the depth is the shortest exit distance along 26
// directions (exact for faces normal to an axis or a diagonal, otherwise an
// overestimate of at most ~13%).
std::optional<double> StencilPenetrationM(const site::Site& site, const Vec3& p);

// Measure of {z in [z_lo, z_hi] : inside(z)} by sampling at step and
// bisecting every change of state to 1 µm. Features thinner than the step
// between two samples of the same state are missed.
double ColumnMeasureM(const std::function<bool(double)>& inside, double z_lo, double z_hi, double step_m);

// A few lines for the terminal.
std::string FormatDigSummary(const DigMetrics& metrics);
// Keys carry units (_m, _m3, _s); infinities become null.
nlohmann::json DigMetricsToJson(const DigMetrics& metrics);
// Atomic write of DigMetricsToJson, pretty-printed.
void WriteDigMetricsJson(const std::string& path, const DigMetrics& metrics);

}  // namespace tools::sim
