// The link-loss proof: many short runs of a scenario, each with the station
// on a random send phase, a random latency jitter and a total outage at a
// random time, and for each the time from the last good frame to the
// controller's safe state with link_timeout, which must stay within the
// link's timeout plus one controller period. From that cycle on the
// setpoints must stop changing: held, setpoint equal to the measured joints.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/link_campaign/station_run.hpp"

namespace tools::link_campaign {

struct PhaseCampaign {
  std::uint32_t runs = 1000;
  std::uint64_t seed = 1;
  double outage_from_s = 0.5;  // the outage time is drawn uniformly in [from, to]
  double outage_to_s = 1.5;
  double latency_s = 0.005;     // fixed one-way latency
  double jitter_max_s = 0.010;  // each run draws its jitter bound in [0, this]
  double send_interval_s = 0.02;
};

// What one run drew and what the telemetry showed.
struct PhaseRun {
  std::uint32_t index = 0;
  std::uint64_t station_seed = 0;
  std::uint32_t phase_us = 0, jitter_us = 0;
  std::uint64_t outage_us = 0;
  std::uint32_t last_good_cycle = 0;    // the last cycle whose good-frame counter rose
  std::uint32_t last_sequence = 0;      // that frame's sequence
  std::int64_t last_arrival_us = 0;     // when that frame arrived (the station's record)
  std::int64_t trip_cycle = -1;         // first cycle in safe state with link_timeout; -1 none
  std::int64_t receipt_to_trip_us = 0;  // trip time minus the last good frame's receipt (its cycle)
  std::int64_t arrival_to_trip_us = 0;  // trip time minus its arrival
  std::int64_t outage_to_trip_us = 0;
  std::uint32_t held_cycles = 0;  // cycles from the trip to the end of the run
  bool held = false;              // every one of them in safe state, setpoint == measured, not moving
  std::string failure;            // "" when every check held
};

struct PhaseCampaignResult {
  PhaseCampaign campaign;
  std::uint32_t timeout_us = 0, period_us = 0;
  std::string scenario;
  std::vector<PhaseRun> runs;
  std::uint32_t failures = 0;
};

PhaseCampaignResult RunLossPhases(const LinkSetup& setup, const sim::Scenario& scenario, const PhaseCampaign& c);

// One run's verdict, from its trace and the station's record: exposed for the tests.
PhaseRun MeasureLossRun(const StationRun& run, std::uint32_t timeout_us, std::uint32_t period_us,
                        std::uint64_t outage_us);

std::string PhaseMarkdown(const PhaseCampaignResult& r);
std::string PhaseJson(const PhaseCampaignResult& r);

}  // namespace tools::link_campaign
