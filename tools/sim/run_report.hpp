// Turns one run into what a user reads: clearance minima per link, filter
// outcomes and work, and (with a site) the soil dug, the volume beyond the
// stencil and the pictures. Also aggregates sweeps over seeds.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "tools/common/incursion_line.hpp"
#include "tools/sim/motion_metrics.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"
#include "tools/sim/shape_metrics.hpp"

namespace tools::sim {

struct ReportOptions {
  std::string out_dir;    // "" : write nothing
  std::string site_path;  // "" : no soil, no dig metrics, no pictures
  bool quiet = false;
  bool pictures = true;
  double min_target_fraction = 0;  // the scenario's "min_target_removed"
};

struct RunReport {
  std::string text;  // the short summary printed to the terminal
  std::string json;  // summary.json
  std::size_t cycles = 0;
  bool tables_valid = false;
  std::map<std::string, double> link_min_clearance_m;  // from telemetry, per link
  double sticky_min_clearance_m = 0;                   // min over sticky links, telemetry
  // Self-collision (docs/self-collision.md): the least self-clearance in
  // telemetry over the configured pairs; infinity with none.
  double self_min_clearance_m = std::numeric_limits<double>::infinity();
  double sticky_min_true_clearance_m = 0;  // exact geometry (needs a site)
  double k_m = 0;
  double slippery_contact_s = 0;
  std::map<std::string, std::size_t> outcome_cycles;
  std::uint32_t max_voxel_reads = 0;
  std::uint32_t max_clearance_passes = 0;  // whole-manipulator passes in one cycle
  double mean_voxel_reads = 0;
  std::uint32_t voxel_read_bound = 0;
  bool have_dig = false;
  double dug_beyond_m3 = 0;
  double dug_beyond_tolerance_m3 = 0;
  double target_m3 = 0;
  double removed_target_m3 = 0;
  double target_fraction = 0;
  double min_target_fraction = 0;  // what the strategy must remove, at least
  double max_teeth_penetration_m = 0;
  ShapeMetrics shape;
  MotionMetrics motion;
  double approach_band_m = 0;
  // Warning zones: the band, the controller's incursion log (its INC lines)
  // and how often the warning output changed (its OUT lines).
  double warning_band_m = 0;
  std::vector<IncursionRecord> incursions;
  std::size_t warning_output_changes = 0;
  std::vector<std::string> files;
  // The safety claims, the shape within tolerance, and at least the
  // scenario's minimum of the target removed (a stalled dig fails).
  bool Passed() const;
  // Only the safety claims: nothing dug beyond the stencil, sticky links
  // clear of k, the teeth never inside the stencil.
  bool SafetyPassed() const;
};

RunReport ReportRun(const RunResult& result, const ReportOptions& options);

class SweepReport {
 public:
  void Add(std::uint64_t seed, const RunReport& run);
  bool AllPassed(bool safety_only = false) const;
  std::string Text(const Scenario& scenario) const;
  std::string Json(const Scenario& scenario) const;

 private:
  std::vector<std::pair<std::uint64_t, RunReport>> runs_;
};

}  // namespace tools::sim
