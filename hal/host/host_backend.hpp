// The host backend of the HAL: the simulated excavator (hal::SimulatedMachine)
// driven by a run script, the table image from memory (loaded from a file by
// the simulator), and hooks through which the simulator observes each cycle.
// Host-only: it may use the standard library.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/cycle/controller_config.hpp"
#include "core/cycle/cycle_types.hpp"
#include "core/status.hpp"
#include "hal/common/simulated_machine.hpp"

namespace hal::host {

// A test hook: one HAL call fails with `status` in the cycles
// [from_cycle, from_cycle + cycles) of the simulated machine (its cycle
// index, which is the telemetry's cycle). Never, by default.
struct InjectedFailure {
  static constexpr std::uint32_t kNever = 0xFFFFFFFFu;
  std::uint32_t from_cycle = kNever;
  std::uint32_t cycles = kNever;  // kNever: to the end of the run
  core::Status status = core::Status::kFailedPrecondition;

  bool At(std::uint32_t cycle) const { return cycle >= from_cycle && cycle - from_cycle < cycles; }
};

struct HostRun {
  std::vector<std::uint8_t> table_image;  // the image bytes (copied into aligned storage)
  std::vector<std::uint8_t> run_script;   // a compiled scenario
  std::uint32_t expected_machine_id = 0;  // 0: the run script's, else this
  std::int32_t k_override_um = 0;         // > 0: requested instead of the script's k
  // Called once per cycle after the controller's telemetry, with the plant's
  // true joints, so the simulator can log, cut soil and draw.
  std::function<void(const core::TelemetryRecord&, const core::JointAngles& actual)> on_cycle;
  std::function<void(const std::string&)> on_log;

  // Failures to inject (hal/include/hal/hal.hpp says what each one means).
  // A failed read still reads the machine, so the plant's noise sequence
  // stays that of a run without it; a failed write does not reach the
  // machine; a failed telemetry record does not reach on_cycle.
  core::Status init_status = core::Status::kOk;  // what hal::Init returns
  InjectedFailure fail_read_joints;
  InjectedFailure fail_read_operator;
  InjectedFailure fail_write_setpoints;
  InjectedFailure fail_send_telemetry;
};

// Must be called before firmware::RunController(). Not kOk when the run
// script is refused; ConfigureError() then says why.
[[nodiscard]] core::Status Configure(HostRun& run);
// Why the last Configure failed; "" after one that succeeded.
const char* ConfigureError();

const SimulatedMachine& Machine();
// The configuration the controller runs with (k resolved as the firmware
// loop resolves it), and where its k came from.
const core::ControllerConfig& EffectiveConfig();
core::KSource EffectiveKSource();

}  // namespace hal::host
