#include "tools/campaign/dig.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tools/common/atomic_file.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/sim/run_report.hpp"
#include "tools/sim/runner.hpp"
#include "tools/tables/image_writer.hpp"

namespace tools::campaign {
namespace {

// Uniform in [lo, hi] from the top 53 bits: no std distribution, whose
// algorithm differs between standard libraries.
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

// The longest run of cycles in which the operator commands a translation but
// the true teeth move slower than kStoppedSpeed_m_per_s (seconds).
double LongestStop(const sim::RunTrace& trace) {
  std::size_t run = 0, longest = 0;
  for (std::size_t i = 1; i < trace.samples.size(); ++i) {
    const sim::TraceSample& s = trace.samples[i];
    const core::Vec3Um& c = s.telemetry.commanded_um;
    const bool commanded = c.x != 0 || c.y != 0 || c.z != 0;
    const double speed = Norm(s.teeth_m - trace.samples[i - 1].teeth_m) / trace.period_s;
    run = commanded && speed < kStoppedSpeed_m_per_s ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  return static_cast<double>(longest) * trace.period_s;
}

}  // namespace

sim::Scenario Randomise(const sim::Scenario& reference, std::uint64_t seed, const Noise& noise) {
  sim::Scenario s = reference;
  // Decorrelated from the operator error's stream, which takes `seed` itself.
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 0x5851F42D4C957F2Dull);
  s.error.direction_deg = noise.direction_deg;
  s.error.magnitude = noise.magnitude;
  s.error.seed = seed;
  s.plant.noise_deg = Uniform(rng, 0, noise.noise_deg_max);
  s.plant.noise_seed = static_cast<std::uint32_t>(rng() >> 32) | 1u;
  s.plant.lag_s = Uniform(rng, noise.lag_min_s, noise.lag_max_s);
  for (sim::Phase& p : s.phases) p.duration_s *= Uniform(rng, 1 - noise.duration_spread, 1 + noise.duration_spread);
  return s;
}

std::string NoisyScenarioJson(const std::string& reference_path, const sim::Scenario& noisy) {
  nlohmann::json j = JsonReader::ParseFile(reference_path);
  j["name"] = noisy.name;
  j["plant"]["lag_ms"] = noisy.plant.lag_s * 1000;
  j["plant"]["noise_deg"] = noisy.plant.noise_deg;
  j["plant"]["noise_seed"] = noisy.plant.noise_seed;
  j["operator_error"]["direction_deg"] = noisy.error.direction_deg;
  j["operator_error"]["magnitude"] = noisy.error.magnitude;
  j["operator_error"]["seed"] = noisy.error.seed;
  for (std::size_t i = 0; i < noisy.phases.size() && i < j["phases"].size(); ++i) {
    j["phases"][i]["duration_s"] = noisy.phases[i].duration_s;
  }
  return j.dump(2) + "\n";
}

bool DigResult::StencilViolated() const {
  return !tables_valid || beyond_stencil_m3 > beyond_tolerance_m3 || teeth_penetration_m > 0;
}

bool DigResult::IncursionBelowK() const { return !tables_valid || sticky_min_true_m < k_m - 1e-9; }

bool Stalled(const DigResult& r) {
  return r.target_fraction < r.min_target_fraction || r.longest_stop_s >= kStallStop_s;
}

DigResult RunDig(const DigInputs& in) {
  const sim::Scenario scenario = Randomise(sim::LoadScenario(in.scenario), in.seed, in.noise);
  sim::RunInputs run;
  run.image = ReadBinaryFile(in.tables);
  run.expected_machine_id = Fnv1a32(JsonReader::ParseFile(in.machine).dump());
  run.script = sim::CompileRunScript(scenario, run.expected_machine_id, 0);
  run.scenario_name = scenario.name;
  run.period_s = scenario.period_s;
  const sim::RunResult result = sim::RunSimulation(run);

  sim::ReportOptions options;  // no out_dir: nothing written, no pictures
  options.site_path = in.site;
  options.quiet = true;
  options.min_target_fraction = scenario.min_target_fraction;
  const sim::RunReport report = sim::ReportRun(result, options);

  DigResult r;
  r.stencil = in.stencil;
  r.seed = in.seed;
  r.tables_valid = result.tables_valid;
  r.k_m = report.k_m;
  r.lag_s = scenario.plant.lag_s;
  r.noise_deg = scenario.plant.noise_deg;
  for (const sim::Phase& p : scenario.phases) r.duration_s += p.duration_s;
  r.cycles = report.cycles;
  const auto safe = report.outcome_cycles.find("safe_state");
  r.safe_state_cycles = safe == report.outcome_cycles.end() ? 0 : safe->second;
  r.beyond_stencil_m3 = report.dug_beyond_m3;
  r.beyond_tolerance_m3 = report.dug_beyond_tolerance_m3;
  r.teeth_penetration_m = report.max_teeth_penetration_m;
  r.sticky_min_estimate_m = std::isfinite(report.sticky_min_clearance_m) ? report.sticky_min_clearance_m : -1.0;
  r.sticky_min_true_m = report.have_dig ? report.sticky_min_true_clearance_m : -1.0;
  r.target_fraction = report.target_fraction;
  r.min_target_fraction = scenario.min_target_fraction;
  r.longest_stop_s = LongestStop(result.trace);
  r.shape_within_tolerance = report.have_dig && report.shape.WithinTolerance();
  return r;
}

std::string TsvHeader() {
  return "stencil\tseed\ttables_valid\tk_m\tlag_s\tnoise_deg\tduration_s\tcycles\tsafe_state_cycles\t"
         "beyond_stencil_m3\tbeyond_tolerance_m3\tteeth_penetration_m\tsticky_min_estimate_m\tsticky_min_true_m\t"
         "target_fraction\tmin_target_fraction\tlongest_stop_s\tshape_ok\tstencil_violated\tincursion_below_k\t"
         "stalled\tend";
}

std::string TsvLine(const DigResult& r) {
  std::ostringstream o;
  o.precision(9);
  o << r.stencil << '\t' << r.seed << '\t' << (r.tables_valid ? 1 : 0) << '\t' << r.k_m << '\t' << r.lag_s << '\t'
    << r.noise_deg << '\t' << r.duration_s << '\t' << r.cycles << '\t' << r.safe_state_cycles << '\t'
    << r.beyond_stencil_m3 << '\t' << r.beyond_tolerance_m3 << '\t' << r.teeth_penetration_m << '\t'
    << r.sticky_min_estimate_m << '\t' << r.sticky_min_true_m << '\t' << r.target_fraction << '\t'
    << r.min_target_fraction << '\t' << r.longest_stop_s << '\t' << (r.shape_within_tolerance ? 1 : 0) << '\t'
    << (r.StencilViolated() ? 1 : 0) << '\t' << (r.IncursionBelowK() ? 1 : 0) << '\t'
    << (Stalled(r) ? 1 : 0)
    // The last column marks a complete line: a dig killed mid-write is redone.
    << "\tok";
  return o.str();
}

}  // namespace tools::campaign
