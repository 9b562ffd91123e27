// The host backend of the HAL: the simulated excavator (hal::SimulatedMachine)
// driven by a run script, the table image from memory (loaded from a file by
// the simulator), and hooks through which the simulator observes each cycle.
// Host-only: it may use the standard library.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/cycle/controller.hpp"
#include "core/cycle/cycle_types.hpp"
#include "hal/common/simulated_machine.hpp"

namespace hal::host {

struct HostRun {
  std::vector<std::uint8_t> table_image;  // the image bytes (copied into aligned storage)
  std::vector<std::uint8_t> run_script;   // a compiled scenario
  std::uint32_t expected_machine_id = 0;  // 0: the run script's, else this
  std::int32_t k_override_um = 0;         // > 0: requested instead of the script's k
  // Called once per cycle after the controller's telemetry, with the plant's
  // true joints, so the simulator can log, cut soil and draw.
  std::function<void(const core::TelemetryRecord&, const core::JointAngles& actual)> on_cycle;
  std::function<void(const std::string&)> on_log;
};

// Must be called before firmware::RunController(). Returns an error text, or
// "" when the run script is valid.
std::string Configure(HostRun& run);

const SimulatedMachine& Machine();
// The configuration the controller runs with (k resolved as the firmware
// loop resolves it), and where its k came from.
const core::ControllerConfig& EffectiveConfig();
core::KSource EffectiveKSource();

}  // namespace hal::host
