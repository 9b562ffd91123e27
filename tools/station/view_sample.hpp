// One moment of the machine as the page shows it, whatever it came from:
// a live telemetry record, a row of the simulator's log.csv or a board's
// TLM line. The page gets it as JSON with the links posed.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/cycle/cycle_types.hpp"
#include "tools/station/machine_view.hpp"
#include "tools/station/telemetry_decode.hpp"

namespace tools::station {

struct ViewSample {
  std::uint64_t cycle = 0;
  double time_s = 0;
  core::JointAngles measured{};
  std::array<int, 4> command{};  // reach, swing, lift, curl, per mille
  bool acknowledge = false;
  std::vector<double> clearance_mm;  // per link
  double clearance_min_mm = 0;
  std::string outcome = "free";
  std::array<bool, 3> lambda{true, true, true};
  std::string status = "running";
  std::string fault = "none";
  std::string link_state = "timed_out";
  std::optional<double> link_age_ms;  // none before any good frame
  std::array<std::uint64_t, 9> counters{};
  std::vector<std::string> zones;  // per link: clear, warning, stop or unknown (none from an older log.csv)
  // Self-collision: the minimum over the configured link pairs and the pair
  // ("bucket/house"); none when no pair is configured (or an older log).
  std::optional<double> self_clearance_mm;
  std::string self_pair;
};

// "bucket/house" for a pair's triangular index (core/clearance/self_clearance.hpp),
// "" for 0xFF (no pair) or an index beyond the pairs.
std::string SelfPairName(std::uint8_t index);

ViewSample FromTelemetry(const Telemetry& t, std::size_t link_count);

// "contact": the filter changed or refused the command; "fault": a latched fault.
bool IsContact(const ViewSample& s);
bool IsFault(const ViewSample& s);

// {t, cycle, q (deg), cmd, ack, cl (mm), cmin, mode, lam, status, fault, ls, age, ctr, zones, self, L, teeth};
// self is null or {mm, pair}.
nlohmann::json SampleJson(const ViewSample& s, const MachineView& machine);

}  // namespace tools::station
