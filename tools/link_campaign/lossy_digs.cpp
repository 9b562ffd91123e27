#include "tools/link_campaign/lossy_digs.hpp"

#include <cmath>

#include "tools/common/tool_error.hpp"
#include "tools/sim/run_report.hpp"

namespace tools::link_campaign {
namespace {

constexpr double kLingerAfterScript_s = 0.5;

void CountTrip(const core::TelemetryRecord& t, LossyDig& d) {
  if (t.link.counters.good == 0) {
    ++d.boot_trips;
  } else if (t.fault == core::FaultCode::kLinkTimeout) {
    ++d.timeout_trips;
  } else if (t.fault == core::FaultCode::kLinkDegraded) {
    ++d.degraded_trips;
  } else {
    ++d.other_trips;
  }
}

LossyDig RunOne(const LinkSetup& setup, const LossyStencil& st, const sim::Scenario& scenario,
                const sim::StationLinkModel& link, const LossyCampaign& c) {
  sim::StationOperator op;
  op.recover = true;
  op.ack_frames = c.ack_frames;
  const StationRun run = RunWithStation(setup, scenario, link, op, c.tail_s, true, kLingerAfterScript_s);
  sim::ReportOptions options;  // no out_dir: nothing written
  options.site_path = st.site;
  options.quiet = true;
  options.pictures = false;
  options.min_target_fraction = scenario.min_target_fraction;
  const sim::RunReport report = sim::ReportRun(run.result, options);
  LossyDig d;
  d.stencil = st.name;
  d.rate = link.loss_rate;
  d.station_seed = link.seed;
  d.tables_valid = run.result.tables_valid;
  d.safety_passed = report.SafetyPassed();
  d.k_m = report.k_m;
  d.beyond_stencil_m3 = report.dug_beyond_m3;
  d.beyond_tolerance_m3 = report.dug_beyond_tolerance_m3;
  d.teeth_penetration_m = report.max_teeth_penetration_m;
  d.sticky_min_true_m = report.have_dig ? report.sticky_min_true_clearance_m : -1.0;
  d.target_fraction = report.target_fraction;
  d.period_s = scenario.period_s;
  d.script_s = run.script_cycles * scenario.period_s;
  d.station = run.station;
  d.finish_s =
      run.station.script_end_us == sim::kNoOutage ? -1.0 : static_cast<double>(run.station.script_end_us) * 1e-6;
  MeasureLink(run, scenario.period_s, d);
  return d;
}

}  // namespace

void MeasureLink(const StationRun& run, double period_s, LossyDig& d) {
  const std::vector<sim::TraceSample>& s = run.result.trace.samples;
  d.cycles = static_cast<std::uint32_t>(s.size());
  if (!s.empty()) d.counters = s.back().telemetry.link.counters;
  // The script's part of the run: until the station sent its last command.
  const std::size_t end =
      d.finish_s < 0 ? s.size() : std::min(s.size(), static_cast<std::size_t>(std::llround(d.finish_s / period_s)));
  std::uint32_t previous_good = 0;
  std::size_t held = 0, commanded = 0;
  double commanded_sum = 0, achieved_sum = 0;
  bool safe_before = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const core::TelemetryRecord& t = s[i].telemetry;
    const bool safe = t.status == core::CycleStatus::kSafeState;
    if (safe) ++d.safe_state_cycles;
    if (safe && !safe_before) CountTrip(t, d);
    safe_before = safe;
    const bool fresh = t.link.counters.good > previous_good;
    previous_good = t.link.counters.good;
    if (i >= end) continue;
    if (!fresh) ++held;
    const core::Vec3Um& c = t.commanded_um;
    if (i > 0 && (c.x != 0 || c.y != 0 || c.z != 0)) {
      ++commanded;
      commanded_sum += std::sqrt(double(c.x) * c.x + double(c.y) * c.y + double(c.z) * c.z) * 1e-6 / period_s;
      achieved_sum += Norm(s[i].teeth_m - s[i - 1].teeth_m) / period_s;
    }
  }
  d.held_fraction = end == 0 ? 0 : static_cast<double>(held) / static_cast<double>(end);
  if (commanded > 0) {
    d.commanded_speed_m_per_s = commanded_sum / static_cast<double>(commanded);
    d.achieved_speed_m_per_s = achieved_sum / static_cast<double>(commanded);
  }
}

std::vector<LossyDig> RunLossyDigs(const std::vector<LossyStencil>& stencils, const LossyCampaign& c) {
  if (stencils.empty() || c.rates.empty() || c.seeds < 1) {
    throw ToolError("lossy", "", "expected at least one stencil, one loss rate and one seed");
  }
  std::vector<LossyDig> out;
  for (const LossyStencil& st : stencils) {
    const LinkSetup setup = LoadSetup(st.tables);
    const sim::Scenario scenario = sim::LoadScenario(st.scenario);
    for (const double rate : c.rates) {
      for (std::uint32_t k = 0; k < c.seeds; ++k) {
        // The same draws at every rate: a seed's phase and jitter stay, only the loss changes.
        std::mt19937_64 rng((c.seed + k) * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull);
        sim::StationLinkModel link;
        link.send_interval_us = static_cast<std::uint32_t>(std::llround(c.send_interval_s * 1e6));
        link.phase_us = static_cast<std::uint32_t>(rng() % link.send_interval_us);
        link.latency_us = static_cast<std::uint32_t>(std::llround(c.latency_s * 1e6));
        link.jitter_us = static_cast<std::uint32_t>(std::llround(c.jitter_s * 1e6));
        link.loss_rate = rate;
        link.clock_offset_us = 1000000000ull + rng() % 1000000000000ull;
        link.seed = rng() | 1u;
        out.push_back(RunOne(setup, st, scenario, link, c));
      }
    }
  }
  return out;
}

bool AllSafe(const std::vector<LossyDig>& digs) {
  for (const LossyDig& d : digs) {
    if (!d.tables_valid || !d.safety_passed) return false;
  }
  return true;
}

}  // namespace tools::link_campaign
