// One run of a scenario with its frames from a simulated operator station
// (tools/sim/simulated_station.hpp) instead of the script's own operator:
// the firmware's loop in virtual time, as stickslip-sim runs it.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"
#include "tools/sim/simulated_station.hpp"

namespace tools::link_campaign {

// The table image and the machine it was built for, read once per campaign.
struct LinkSetup {
  std::vector<std::uint8_t> image;
  std::uint32_t machine_id = 0;  // the image's own (the station's destination)
};

// Throws ToolError when the file cannot be read or is no valid table image.
LinkSetup LoadSetup(const std::string& tables_path);

struct StationRun {
  sim::RunResult result;
  std::vector<sim::StationDelivery> deliveries;
  sim::StationStats station;
  std::uint32_t script_cycles = 0;  // the scenario's, without the tail
};

// Runs `scenario` with the station playing it. `tail_s` of neutral are
// appended to the run (not to the station's script) for a station that
// paused to recover; with `stop_when_done` the run ends `linger_s` after
// the station sent its script's last command.
StationRun RunWithStation(const LinkSetup& setup, const sim::Scenario& scenario, const sim::StationLinkModel& link,
                          const sim::StationOperator& op, double tail_s = 0, bool stop_when_done = false,
                          double linger_s = 0);

// The scenario cut to its first `seconds` (the last phase kept shortens).
sim::Scenario Truncated(const sim::Scenario& scenario, double seconds);

// Uniform in [lo, hi] from the top 53 bits (no std distribution, whose
// algorithm differs between standard libraries).
double Uniform(std::mt19937_64& rng, double lo, double hi);

}  // namespace tools::link_campaign
