#include "tools/link_campaign/loss_phases.hpp"

#include <cmath>
#include <sstream>

#include "core/link/link_monitor.hpp"
#include "hal/common/run_script.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::link_campaign {
namespace {

constexpr double kTailAfterTimeout_s = 0.5;  // run on this long after the latest possible trip

std::string Cycle(const char* what, std::uint32_t cycle) {
  return std::string(what) + " at cycle " + std::to_string(cycle);
}

// The index of the last sample whose good-frame counter rose; -1 if none did.
std::int64_t LastGoodSample(const sim::RunTrace& trace) {
  std::int64_t last = -1;
  std::uint32_t previous = 0;
  for (std::size_t i = 0; i < trace.samples.size(); ++i) {
    const std::uint32_t good = trace.samples[i].telemetry.link.counters.good;
    if (good > previous) last = static_cast<std::int64_t>(i);
    previous = good;
  }
  return last;
}

// From the trip on: held in safe state with link_timeout, the setpoint the
// measured joints, the plant not moving.
bool HeldFrom(const sim::RunTrace& trace, std::size_t trip, std::string& why) {
  const sim::TraceSample& first = trace.samples[trip];
  for (std::size_t i = trip; i < trace.samples.size(); ++i) {
    const core::TelemetryRecord& t = trace.samples[i].telemetry;
    if (t.status != core::CycleStatus::kSafeState || t.fault != core::FaultCode::kLinkTimeout) {
      why = Cycle("left the safe state", t.cycle);
      return false;
    }
    if (!(t.setpoint == t.measured)) {
      why = Cycle("setpoint differs from the measured joints", t.cycle);
      return false;
    }
    if (!(trace.samples[i].actual == first.actual)) {
      why = Cycle("the plant moved after the trip", t.cycle);
      return false;
    }
  }
  return true;
}

void Check(bool ok, PhaseRun& r, const std::string& what) {
  if (!ok && r.failure.empty()) r.failure = what;
}

}  // namespace

PhaseRun MeasureLossRun(const StationRun& run, std::uint32_t timeout_us, std::uint32_t period_us,
                        std::uint64_t outage_us) {
  PhaseRun r;
  r.outage_us = outage_us;
  const sim::RunTrace& trace = run.result.trace;
  if (!run.result.tables_valid) {
    r.failure = "tables refused: " + run.result.tables_error;
    return r;
  }
  const std::int64_t last = LastGoodSample(trace);
  if (last < 0) {
    r.failure = "no good frame in the whole run";
    return r;
  }
  const core::TelemetryRecord& good = trace.samples[static_cast<std::size_t>(last)].telemetry;
  r.last_good_cycle = good.cycle;
  r.last_sequence = good.link.last_sequence;
  for (auto d = run.deliveries.rbegin(); d != run.deliveries.rend(); ++d) {
    if (d->sequence == r.last_sequence) {
      r.last_arrival_us = d->arrival_us;
      break;
    }
  }
  for (std::size_t i = 0; i < trace.samples.size(); ++i) {
    const core::TelemetryRecord& t = trace.samples[i].telemetry;
    if (t.status != core::CycleStatus::kSafeState) continue;
    if (t.fault != core::FaultCode::kLinkTimeout || static_cast<std::int64_t>(i) <= last) {
      r.failure = Cycle("safe state with ", t.cycle) + " fault " + core::FaultCodeName(t.fault) +
                  " (the last good frame came at cycle " + std::to_string(r.last_good_cycle) + ")";
      return r;
    }
    r.trip_cycle = static_cast<std::int64_t>(i);
    break;
  }
  if (r.trip_cycle < 0) {
    r.failure =
        "no safe state with link_timeout by the run's end (" + std::to_string(trace.samples.size()) + " cycles)";
    return r;
  }
  const std::size_t trip = static_cast<std::size_t>(r.trip_cycle);
  const std::int64_t trip_us = static_cast<std::int64_t>(trace.samples[trip].telemetry.time_us);
  r.trip_cycle = trace.samples[trip].telemetry.cycle;
  r.receipt_to_trip_us = trip_us - static_cast<std::int64_t>(good.time_us);
  r.arrival_to_trip_us = trip_us - r.last_arrival_us;
  r.outage_to_trip_us = trip_us - static_cast<std::int64_t>(outage_us);
  r.held_cycles = static_cast<std::uint32_t>(trace.samples.size() - trip);
  std::string why;
  r.held = HeldFrom(trace, trip, why);
  const std::int64_t bound = std::int64_t{timeout_us} + period_us;
  Check(r.receipt_to_trip_us >= timeout_us && r.receipt_to_trip_us <= bound, r,
        "last good receipt to safe state " + std::to_string(r.receipt_to_trip_us) + " us, outside [timeout, " +
            std::to_string(bound) + "]");
  Check(r.arrival_to_trip_us >= timeout_us && r.arrival_to_trip_us <= bound, r,
        "last good arrival to safe state " + std::to_string(r.arrival_to_trip_us) + " us, outside [timeout, " +
            std::to_string(bound) + "]");
  Check(r.held, r, why);
  return r;
}

PhaseCampaignResult RunLossPhases(const LinkSetup& setup, const sim::Scenario& scenario, const PhaseCampaign& c) {
  if (c.runs < 1 || c.outage_from_s < 0.1 || c.outage_to_s < c.outage_from_s || c.outage_to_s > 60) {
    throw ToolError("loss-phases", "", "expected at least one run and 0.1 s <= outage from <= outage to <= 60 s");
  }
  PhaseCampaignResult out;
  out.campaign = c;
  out.scenario = scenario.name;
  const double timeout_s = scenario.link.timeout_s;
  const sim::Scenario shortened = Truncated(scenario, c.outage_to_s + timeout_s + kTailAfterTimeout_s);
  const sim::CompiledScript probe = sim::CompileRunScript(shortened, setup.machine_id, 0);
  hal::RunScript script;
  if (script.Load(probe.bytes.data(), probe.bytes.size()) != core::Status::kOk) {
    throw ToolError(scenario.path, "", std::string("the compiled run script is refused: ") + script.error());
  }
  core::link::LinkConfig config{};
  hal::ApplyRunLinkSettings(script.settings(), config);
  out.timeout_us = config.timeout_us;
  out.period_us = script.settings().period_us;
  std::mt19937_64 rng(c.seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull);
  for (std::uint32_t i = 0; i < c.runs; ++i) {
    sim::StationLinkModel link;
    link.send_interval_us = static_cast<std::uint32_t>(std::llround(c.send_interval_s * 1e6));
    link.phase_us = static_cast<std::uint32_t>(rng() % link.send_interval_us);
    link.latency_us = static_cast<std::uint32_t>(std::llround(c.latency_s * 1e6));
    link.jitter_us = static_cast<std::uint32_t>(std::llround(Uniform(rng, 0, c.jitter_max_s) * 1e6));
    link.outage_from_us = static_cast<std::uint64_t>(std::llround(Uniform(rng, c.outage_from_s, c.outage_to_s) * 1e6));
    link.clock_offset_us = 1000000000ull + rng() % 1000000000000ull;  // unrelated clocks
    link.seed = rng() | 1u;
    const StationRun run = RunWithStation(setup, shortened, link, {});
    PhaseRun r = MeasureLossRun(run, out.timeout_us, out.period_us, link.outage_from_us);
    r.index = i;
    r.station_seed = link.seed;
    r.phase_us = link.phase_us;
    r.jitter_us = link.jitter_us;
    if (!r.failure.empty()) ++out.failures;
    out.runs.push_back(r);
  }
  return out;
}

}  // namespace tools::link_campaign
