// Scenario files (JSON, docs/simulation.md): the operator's strategy as
// timed phases of motion components (method §4), the simulated plant, and
// the operator's random error. Compiled into a hal::RunScript, the binary
// form that both the host HAL and the boards replay.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hal/common/run_script.hpp"
#include "tools/sim/run_trace.hpp"

namespace tools::sim {

struct Phase {
  std::string name;
  double duration_s = 0;
  // Joystick deflection per axis in [-1, 1]: reach out +, swing left +,
  // lift up +, curl in +.
  double reach = 0, swing = 0, lift = 0, curl = 0;
  bool acknowledge = false;                                       // hold the fault-acknowledge button
  bool link_lost = false;                                         // the station sends no frame: the link is lost
  hal::ScriptLinkFault link_fault = hal::ScriptLinkFault::kNone;  // what each frame of the phase suffers
};

// The operator link as the scenario's station runs it ("link").
struct LinkSettings {
  std::uint32_t station_id = 0x53544E31u;  // "STN1"
  double timeout_s = 0.2;
  double max_delay_s = 0.05;
  // Where the frames come from: the phases' station, or a live one (the
  // host's --live transport, a board's link UART).
  hal::RunOperatorSource source = hal::RunOperatorSource::kScript;
};

// The operator's imprecision, re-drawn every hold_s: the command's direction
// is turned by up to direction_deg about a random axis, and its magnitude
// scaled by a factor in [1 - magnitude, 1 + magnitude].
struct OperatorError {
  double direction_deg = 0;
  double magnitude = 0;
  double hold_s = 0.5;
  std::uint64_t seed = 1;
};

struct PlantSettings {
  double lag_s = 0.05;    // first-order hydraulic lag
  int encoder_bits = 20;  // encoder resolution: 2^bits steps per turn
  double noise_deg = 0;   // ± uniform sensor noise
  std::uint32_t noise_seed = 1;
  // "fault": one injected sensor or joint fault (docs/scenario-format.md).
  hal::PlantFaultKind fault = hal::PlantFaultKind::kNone;
  int fault_joint = 0;             // swing, boom, stick, bucket
  double fault_from_s = 0;         // when it starts
  double fault_magnitude_deg = 0;  // the jump (deg), or the drift (deg/s)
};

struct Scenario {
  std::string name;
  std::string path;
  std::string description;
  double period_s = 0.01;
  double k_m = 0;                          // 0: the table image's suggestion, else the controller's default
  double approach_band_m = 0;              // fractional λ: the band above k where the bucket slows (0: off)
  double warning_band_m = 0;               // the warning zone above k (core/cycle/warning_zones.hpp; 0: none)
  std::uint32_t cycle_work_budget = 0;     // work units (core/cycle/work_budget.hpp; 0: the default)
  bool curl_in_contact = false;            // keep a curl in slippery contact when the curled bucket is clear
  std::uint32_t self_collision_pairs = 0;  // "self_collision": link pairs (core/clearance/self_clearance.hpp)
  hal::RunSlideRule slide = hal::RunSlideRule::kDefault;  // "slide": "paper" or "tangent"
  double min_target_fraction = 0;                         // "min_target_removed": what the strategy must dig, 0..1
  double initial_joints_deg[4] = {0, 20, -100, -60};      // swing, boom, stick, bucket
  PlantSettings plant;
  LinkSettings link;
  OperatorError error;
  std::vector<Phase> phases;
};

// Throws ToolError with file and key for bad input.
Scenario LoadScenario(const std::string& path);

// "paper" or "tangent"; anything else is a ToolError at `where`, `key`.
hal::RunSlideRule ParseSlideRule(const std::string& name, const std::string& where, const std::string& key);

struct CompiledScript {
  std::vector<std::uint8_t> bytes;
  std::vector<PhaseInfo> phases;
  std::uint32_t cycle_count = 0;
};

// k_um > 0 replaces the scenario's k_m (--k); seed_override > 0 replaces the
// scenario's error seed (for sweeps).
CompiledScript CompileRunScript(const Scenario& scenario, std::uint32_t machine_id, std::int32_t k_um,
                                std::uint64_t seed_override = 0);

}  // namespace tools::sim
