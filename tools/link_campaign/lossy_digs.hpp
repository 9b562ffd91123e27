// The reference digs over a lossy link: the station drops each frame (both
// ways) with a fixed probability, and its operator acknowledges a link fault
// at neutral and resumes the script (tools/sim/simulated_station.hpp). Each
// dig is judged on the safety claims (run_report) and on how the operator's
// work degrades: time in safe state, target removed, time to finish, speed,
// and how often the controller acted on a held command.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/link/link_state.hpp"
#include "tools/link_campaign/station_run.hpp"

namespace tools::link_campaign {

struct LossyCampaign {
  std::vector<double> rates = {0, 0.01, 0.1, 0.3};
  std::uint32_t seeds = 10;  // digs per stencil and rate
  std::uint64_t seed = 1;
  double latency_s = 0.005;
  double jitter_s = 0.005;
  double send_interval_s = 0.02;
  std::uint32_t ack_frames = 5;
  double tail_s = 30;  // time the run allows after the script for the recoveries' pauses
};

struct LossyStencil {
  std::string name, tables, scenario, site;
};

struct LossyDig {
  std::string stencil;
  double rate = 0;
  std::uint64_t station_seed = 0;
  bool tables_valid = false;
  bool safety_passed = false;
  double k_m = 0;
  double beyond_stencil_m3 = 0, beyond_tolerance_m3 = 0, teeth_penetration_m = 0;
  double sticky_min_true_m = 0;
  double target_fraction = 0;
  double period_s = 0.01;  // the controller's
  double script_s = 0;     // the scenario's length
  double finish_s = -1;    // when the station sent its script's last command; -1 never
  std::uint32_t cycles = 0;
  std::uint32_t safe_state_cycles = 0;
  // Entries into the safe state: at boot, before any good frame (the first
  // frames lost: the monitor counts that as timed out), then by fault.
  std::uint32_t boot_trips = 0;
  std::uint32_t timeout_trips = 0, degraded_trips = 0, other_trips = 0;
  core::link::LinkCounters counters{};  // at the run's end
  sim::StationStats station;
  double held_fraction = 0;                                        // cycles of the script acting on a held command
  double commanded_speed_m_per_s = 0, achieved_speed_m_per_s = 0;  // means over commanded cycles
};

std::vector<LossyDig> RunLossyDigs(const std::vector<LossyStencil>& stencils, const LossyCampaign& c);

// One dig's measures from its run (exposed for the tests).
void MeasureLink(const StationRun& run, double period_s, LossyDig& d);

std::string LossyMarkdown(const LossyCampaign& c, const std::vector<LossyDig>& digs);
std::string LossyJson(const LossyCampaign& c, const std::vector<LossyDig>& digs);
bool AllSafe(const std::vector<LossyDig>& digs);

}  // namespace tools::link_campaign
