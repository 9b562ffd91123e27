#include "tools/sim/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/cycle/controller.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/sim/site_outputs.hpp"

namespace tools::sim {
namespace {

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

// The per-cycle telemetry folded into r: outcome counts, filter work,
// slippery contact time and each link's minimum clearance (the returned
// vector, in the trace's link order; infinity where a link was never
// measured).
std::vector<double> SummariseTelemetry(const RunTrace& trace, RunReport& r) {
  std::vector<double> link_min(trace.link_names.size(), std::numeric_limits<double>::infinity());
  std::uint64_t reads = 0;
  std::size_t contact_cycles = 0;
  for (const TraceSample& s : trace.samples) {
    const core::TelemetryRecord& t = s.telemetry;
    r.outcome_cycles[t.fault != core::FaultCode::kNone ? std::string("safe_state")
                                                       : core::FilterOutcomeName(t.outcome)]++;
    if (t.fault != core::FaultCode::kNone) continue;
    for (std::size_t l = 0; l < link_min.size(); ++l)
      link_min[l] = std::min(link_min[l], t.link_clearance_um[l] * 1e-6);
    if (t.self_pair != 0xFF) r.self_min_clearance_m = std::min(r.self_min_clearance_m, t.self_clearance_um * 1e-6);
    r.max_voxel_reads = std::max(r.max_voxel_reads, t.voxel_reads);
    r.max_clearance_passes = std::max<std::uint32_t>(r.max_clearance_passes, t.clearance_passes);
    reads += t.voxel_reads;
    if (core::IsSlide(t.outcome) || t.contact_spheres > 0) ++contact_cycles;
  }
  for (std::size_t l = 0; l < link_min.size(); ++l) {
    r.link_min_clearance_m[trace.link_names[l]] = link_min[l];
    if (trace.link_modes[l] == core::LinkMode::kSticky)
      r.sticky_min_clearance_m = std::min(r.sticky_min_clearance_m, link_min[l]);
  }
  r.mean_voxel_reads = r.cycles ? static_cast<double>(reads) / static_cast<double>(r.cycles) : 0;
  r.slippery_contact_s = static_cast<double>(contact_cycles) * trace.period_s;
  return link_min;
}

// The out directory, the site's outputs (the dig and shape figures, when a
// site is given and the tables loaded) and the cycle log.
void WriteRunFiles(const RunResult& result, const ReportOptions& options, RunReport& r) {
  const RunTrace& trace = result.trace;
  if (!options.out_dir.empty()) std::filesystem::create_directories(options.out_dir);
  if (!options.site_path.empty() && result.tables_valid) AddSiteOutputs(trace, options, r);
  if (!options.out_dir.empty()) {
    WriteCycleCsv(trace, options.out_dir + "/log.csv");
    r.files.push_back(options.out_dir + "/log.csv");
  }
}

void FormatDigText(const RunReport& r, std::ostringstream& o) {
  o << "  true min clearance of sticky links (exact geometry): " << Fixed(r.sticky_min_true_clearance_m * 100, 1)
    << " cm\n";
  o << "  dug beyond the stencil: " << Fixed(r.dug_beyond_m3 * 1000, 2) << " L (tolerance "
    << Fixed(r.dug_beyond_tolerance_m3 * 1000, 2) << " L)\n";
  o << "  target removed: " << Fixed(r.target_fraction * 100, 1) << " % of " << Fixed(r.target_m3, 2) << " m^3";
  if (r.min_target_fraction > 0) {
    o << " (the scenario expects >= " << Fixed(r.min_target_fraction * 100, 1)
      << " %: " << (r.target_fraction >= r.min_target_fraction ? "yes" : "NO, the dig stalled") << ")";
  }
  o << "\n";
  o << "  shape: soil left above the stencil where cut: median " << Fixed(r.shape.residual_median_m * 100, 1)
    << " cm, mean " << Fixed(r.shape.residual_mean_m * 100, 1) << " cm, p90 " << Fixed(r.shape.residual_p90_m * 100, 1)
    << " cm (tolerance k + rho*sqrt3 + delta + beta = " << Fixed(r.shape.tolerance_m * 100, 1) << " cm) over "
    << r.shape.cut_cells << " cells\n";
  o << "  teeth offset from the stencil while sliding: " << Fixed(r.shape.contact_offset_min_m * 100, 1) << " .. "
    << Fixed(r.shape.contact_offset_max_m * 100, 1) << " cm, median " << Fixed(r.shape.contact_offset_median_m * 100, 1)
    << " cm, mean " << Fixed(r.shape.contact_offset_mean_m * 100, 1) << " cm, p90 "
    << Fixed(r.shape.contact_offset_p90_m * 100, 1)
    << " cm; shape within tolerance: " << (r.shape.WithinTolerance() ? "yes" : "NO") << "\n";
  o << "  deepest teeth point into the stencil: " << Fixed(r.max_teeth_penetration_m * 100, 2)
    << " cm (<= 0 means never inside)\n";
}

// The incursion log's summary: how many, of which zone, the least clearance
// and the longest, per link.
void FormatIncursionText(const RunTrace& trace, const RunReport& r, std::ostringstream& o) {
  std::size_t stop = 0;
  double least_m = std::numeric_limits<double>::infinity(), longest_s = 0;
  std::map<std::string, std::size_t> per_link;
  for (const IncursionRecord& e : r.incursions) {
    stop += e.zone == "stop" ? 1 : 0;
    least_m = std::min(least_m, static_cast<double>(e.min_clearance_um) * 1e-6);
    longest_s = std::max(longest_s, static_cast<double>(e.duration_us) * 1e-6);
    ++per_link[e.link < trace.link_names.size() ? trace.link_names[e.link] : "link " + std::to_string(e.link)];
  }
  o << "  warning zones (w = " << Fixed(r.warning_band_m * 100, 1) << " cm): " << r.incursions.size() << " incursions ("
    << r.incursions.size() - stop << " warning, " << stop << " stop)";
  if (!r.incursions.empty()) {
    o << ", least clearance " << Fixed(least_m * 100, 1) << " cm, longest " << Fixed(longest_s, 2) << " s, lost "
      << r.incursions.back().lost << ";";
    for (const auto& [name, n] : per_link) o << " " << name << " " << n;
  }
  o << "; warning output changed " << r.warning_output_changes << " times\n";
}

std::string FormatRunText(const RunResult& result, const std::vector<double>& link_min, const RunReport& r) {
  const RunTrace& trace = result.trace;
  std::ostringstream o;
  o << "scenario " << trace.scenario_name << ": " << r.cycles << " cycles ("
    << Fixed(static_cast<double>(r.cycles) * trace.period_s, 2) << " s at " << Fixed(trace.period_s * 1000, 1)
    << " ms), k = " << Fixed(r.k_m * 100, 1) << " cm\n";
  if (!result.tables_valid) o << "  TABLES REFUSED: " << result.tables_error << " (safe state for the whole run)\n";
  o << "  minimum clearance per link (conservative estimate):\n";
  for (std::size_t l = 0; l < link_min.size(); ++l) {
    o << "    " << trace.link_names[l] << " ("
      << (trace.link_modes[l] == core::LinkMode::kSlippery ? "slippery" : "sticky")
      << "): " << (std::isfinite(link_min[l]) ? Fixed(link_min[l] * 100, 1) + " cm" : std::string("n/a")) << "\n";
  }
  o << "  sticky links >= k: " << (r.sticky_min_clearance_m >= r.k_m - 1e-9 ? "yes" : "NO") << "\n";
  if (std::isfinite(r.self_min_clearance_m)) {
    o << "  self-collision pairs >= k: " << (r.self_min_clearance_m >= r.k_m - 1e-9 ? "yes" : "NO") << " (least "
      << Fixed(r.self_min_clearance_m * 100, 1) << " cm)\n";
  }
  if (r.have_dig) FormatDigText(r, o);
  if (r.motion.first_contact_cycle) {
    o << "  first contact at " << Fixed(r.motion.first_contact_s, 2) << " s, approaching at "
      << Fixed(r.motion.approach_speed_m_per_s, 3) << " m/s (" << Fixed(r.motion.approach_descent_m_per_s, 3)
      << " m/s down); approach band " << Fixed(r.approach_band_m * 100, 1) << " cm slowed " << r.motion.slowed_cycles
      << " cycles\n";
  }
  o << "  teeth jerk: RMS " << Fixed(r.motion.jerk_rms_m_per_s3, 1) << " m/s^3, max "
    << Fixed(r.motion.jerk_max_m_per_s3, 1) << " m/s^3\n";
  FormatIncursionText(trace, r, o);
  o << "  slippery contact: " << Fixed(r.slippery_contact_s, 2) << " s\n  filter outcomes:";
  for (const auto& [name, n] : r.outcome_cycles) o << " " << name << "=" << n;
  o << "\n  filter work per cycle: mean " << Fixed(r.mean_voxel_reads, 0) << ", max " << r.max_voxel_reads
    << " voxel reads (documented bound " << r.voxel_read_bound << "), at most " << r.max_clearance_passes
    << " clearance passes\n";
  for (const auto& f : r.files) o << "  wrote " << f << "\n";
  return o.str();
}

std::string RunJson(const RunResult& result, const RunReport& r) {
  const RunTrace& trace = result.trace;
  nlohmann::json j;
  j["scenario"] = trace.scenario_name;
  j["cycles"] = r.cycles;
  j["period_s"] = trace.period_s;
  j["k_m"] = r.k_m;
  j["tables_valid"] = r.tables_valid;
  j["tables_error"] = result.tables_error;
  for (const auto& [name, v] : r.link_min_clearance_m) j["link_min_clearance_m"][name] = std::isfinite(v) ? v : -1.0;
  j["sticky_min_clearance_m"] = std::isfinite(r.sticky_min_clearance_m) ? r.sticky_min_clearance_m : -1.0;
  j["self_min_clearance_m"] =
      std::isfinite(r.self_min_clearance_m) ? nlohmann::json(r.self_min_clearance_m) : nlohmann::json(nullptr);
  j["slippery_contact_s"] = r.slippery_contact_s;
  j["outcome_cycles"] = r.outcome_cycles;
  nlohmann::json incursions = nlohmann::json::array();
  for (const IncursionRecord& e : r.incursions) {
    incursions.push_back({{"seq", e.sequence},
                          {"link", e.link},
                          {"zone", e.zone},
                          {"start_cycle", e.start_cycle},
                          {"start_s", static_cast<double>(e.start_time_us) * 1e-6},
                          {"duration_s", static_cast<double>(e.duration_us) * 1e-6},
                          {"min_clearance_m", static_cast<double>(e.min_clearance_um) * 1e-6},
                          {"min_cycle", e.min_cycle},
                          {"min_outcome", e.min_outcome},
                          {"open", e.open}});
  }
  j["warning_zones"] = {{"warning_band_m", r.warning_band_m},
                        {"warning_output_changes", r.warning_output_changes},
                        {"incursions_lost", r.incursions.empty() ? 0 : r.incursions.back().lost},
                        {"incursions", incursions}};
  j["motion"] = {{"approach_band_m", r.approach_band_m},
                 {"first_contact_s", r.motion.first_contact_cycle ? r.motion.first_contact_s : -1.0},
                 {"approach_speed_m_per_s", r.motion.approach_speed_m_per_s},
                 {"approach_descent_m_per_s", r.motion.approach_descent_m_per_s},
                 {"jerk_rms_m_per_s3", r.motion.jerk_rms_m_per_s3},
                 {"jerk_max_m_per_s3", r.motion.jerk_max_m_per_s3},
                 {"slowed_cycles", r.motion.slowed_cycles}};
  j["voxel_reads"] = {{"max", r.max_voxel_reads},
                      {"mean", r.mean_voxel_reads},
                      {"bound", r.voxel_read_bound},
                      {"max_clearance_passes", r.max_clearance_passes}};
  if (r.have_dig) {
    j["dig"] = {{"beyond_stencil_m3", r.dug_beyond_m3},
                {"beyond_tolerance_m3", r.dug_beyond_tolerance_m3},
                {"target_m3", r.target_m3},
                {"removed_target_m3", r.removed_target_m3},
                {"target_fraction", r.target_fraction},
                {"max_teeth_penetration_m", r.max_teeth_penetration_m},
                {"sticky_min_true_clearance_m", r.sticky_min_true_clearance_m},
                {"shape",
                 {{"tolerance_m", r.shape.tolerance_m},
                  {"cut_cells", r.shape.cut_cells},
                  {"residual_mean_m", r.shape.residual_mean_m},
                  {"residual_median_m", r.shape.residual_median_m},
                  {"contact_offset_p90_m", r.shape.contact_offset_p90_m},
                  {"within_tolerance", r.shape.WithinTolerance()},
                  {"residual_p90_m", r.shape.residual_p90_m},
                  {"residual_max_m", r.shape.residual_max_m},
                  {"contact_samples", r.shape.contact_samples},
                  {"contact_offset_min_m", r.shape.contact_offset_min_m},
                  {"contact_offset_mean_m", r.shape.contact_offset_mean_m},
                  {"contact_offset_max_m", r.shape.contact_offset_max_m},
                  {"contact_offset_median_m", r.shape.contact_offset_median_m}}}};
  }
  j["passed"] = r.Passed();
  return j.dump(2) + "\n";
}

}  // namespace

bool RunReport::SafetyPassed() const {
  if (!tables_valid) return false;
  if (sticky_min_clearance_m < k_m - 1e-9) return false;
  if (self_min_clearance_m < k_m - 1e-9) return false;  // infinity with no self pairs
  if (have_dig && dug_beyond_m3 > dug_beyond_tolerance_m3) return false;
  if (have_dig && sticky_min_true_clearance_m < k_m - 1e-9) return false;
  if (have_dig && max_teeth_penetration_m > 0) return false;
  return true;
}

bool RunReport::Passed() const {
  if (!SafetyPassed()) return false;
  if (have_dig && !shape.WithinTolerance()) return false;
  if (have_dig && target_fraction < min_target_fraction) return false;
  return true;
}

RunReport ReportRun(const RunResult& result, const ReportOptions& options) {
  const RunTrace& trace = result.trace;
  RunReport r;
  r.cycles = trace.samples.size();
  r.tables_valid = result.tables_valid;
  r.k_m = trace.k_m;
  r.min_target_fraction = options.min_target_fraction;
  r.sticky_min_clearance_m = std::numeric_limits<double>::infinity();
  r.approach_band_m = trace.approach_band_m;
  r.warning_band_m = trace.warning_band_m;
  r.incursions = ParseIncursionLines(trace.zone_lines, "the controller's INC lines");
  for (const std::string& line : trace.zone_lines) r.warning_output_changes += line.rfind("OUT ", 0) == 0 ? 1 : 0;
  r.motion = ComputeMotionMetrics(trace);
  const std::vector<double> link_min = SummariseTelemetry(trace, r);
  if (!trace.link_spheres.empty()) {
    core::ManipulatorModel model{};
    model.link_count = static_cast<std::uint32_t>(trace.link_spheres.size());
    for (std::size_t l = 0; l < trace.link_spheres.size(); ++l) {
      model.links[l] = {trace.link_spheres[l].data(), static_cast<std::uint32_t>(trace.link_spheres[l].size()),
                        trace.link_modes[l]};
    }
    r.voxel_read_bound =
        core::MaxVoxelReadsPerCycle(model, core::SlideRule::kMaskThenTangent, trace.approach_band_m > 0);
  }

  WriteRunFiles(result, options, r);
  r.text = FormatRunText(result, link_min, r);
  r.json = RunJson(result, r);
  if (!options.out_dir.empty()) {
    WriteFileAtomically(options.out_dir + "/summary.json", r.json);
    r.files.push_back(options.out_dir + "/summary.json");
  }
  return r;
}

void SweepReport::Add(std::uint64_t seed, const RunReport& run) { runs_.emplace_back(seed, run); }

bool SweepReport::AllPassed(bool safety_only) const {
  return !runs_.empty() && std::all_of(runs_.begin(), runs_.end(), [&](const auto& r) {
    return safety_only ? r.second.SafetyPassed() : r.second.Passed();
  });
}

namespace {

struct Spread {
  double min = std::numeric_limits<double>::infinity(), max = -std::numeric_limits<double>::infinity(), sum = 0;
  std::size_t n = 0;
  void Add(double v) {
    min = std::min(min, v);
    max = std::max(max, v);
    sum += v;
    ++n;
  }
  double mean() const { return n ? sum / static_cast<double>(n) : 0; }
};

}  // namespace

std::string SweepReport::Text(const Scenario& scenario) const {
  Spread beyond, fraction, sticky, contact, teeth, median, residual, offset, offset90;
  std::size_t passed = 0;
  for (const auto& [seed, r] : runs_) {
    beyond.Add(r.dug_beyond_m3 * 1000);
    fraction.Add(r.target_fraction * 100);
    sticky.Add(r.sticky_min_clearance_m * 100);
    contact.Add(r.slippery_contact_s);
    teeth.Add(r.max_teeth_penetration_m * 100);
    median.Add(r.shape.residual_median_m * 100);
    residual.Add(r.shape.residual_p90_m * 100);
    offset.Add(r.shape.contact_offset_mean_m * 100);
    offset90.Add(r.shape.contact_offset_p90_m * 100);
    passed += r.Passed() ? 1 : 0;
  }
  std::ostringstream o;
  o << "# Sweep: " << scenario.name << "\n\n"
    << runs_.size() << " runs with operator error ±" << Fixed(scenario.error.direction_deg, 0) << "° direction, ±"
    << Fixed(scenario.error.magnitude * 100, 0) << "% magnitude (re-drawn every " << Fixed(scenario.error.hold_s, 2)
    << " s). Passed: " << passed << "/" << runs_.size() << ".\n\n"
    << "| quantity | min | mean | max |\n|---|---|---|---|\n";
  auto row = [&](const char* name, const Spread& s, int d) {
    o << "| " << name << " | " << Fixed(s.min, d) << " | " << Fixed(s.mean(), d) << " | " << Fixed(s.max, d) << " |\n";
  };
  row("dug beyond the stencil (L)", beyond, 2);
  row("target removed (%)", fraction, 1);
  row("sticky links' min clearance (cm)", sticky, 1);
  row("deepest teeth point into the stencil (cm)", teeth, 2);
  row("slippery contact (s)", contact, 2);
  row("soil left above the stencil, median of cut cells (cm): the shape criterion", median, 1);
  row("soil left above the stencil, p90 of cut cells (cm)", residual, 1);
  row("teeth offset from the stencil while sliding, mean (cm)", offset, 1);
  row("teeth offset from the stencil while sliding, p90 (cm)", offset90, 1);
  if (!runs_.empty()) {
    o << "\nShape tolerance (k + ρ√3 + δ + β): " << Fixed(runs_.front().second.shape.tolerance_m * 100, 1) << " cm.";
    if (scenario.min_target_fraction > 0) {
      o << " The strategy must remove at least " << Fixed(scenario.min_target_fraction * 100, 1) << " % of the target.";
    }
    o << "\n";
  }
  return o.str();
}

std::string SweepReport::Json(const Scenario& scenario) const {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["direction_deg"] = scenario.error.direction_deg;
  j["magnitude"] = scenario.error.magnitude;
  for (const auto& [seed, r] : runs_) {
    j["runs"].push_back({{"seed", seed},
                         {"passed", r.Passed()},
                         {"beyond_stencil_m3", r.dug_beyond_m3},
                         {"target_fraction", r.target_fraction},
                         {"sticky_min_clearance_m", r.sticky_min_clearance_m},
                         {"max_teeth_penetration_m", r.max_teeth_penetration_m},
                         {"slippery_contact_s", r.slippery_contact_s},
                         {"residual_p90_m", r.shape.residual_p90_m},
                         {"contact_offset_mean_m", r.shape.contact_offset_mean_m}});
  }
  j["all_passed"] = AllPassed();
  return j.dump(2) + "\n";
}

}  // namespace tools::sim
