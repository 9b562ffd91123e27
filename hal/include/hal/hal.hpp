// The hardware boundary, as a link-time facade (in the way Pigweed's
// pw_sys_io works): this header declares the functions, and exactly one
// backend defines them: hal/host/ (the simulated excavator) or hal/mps2/
// (the QEMU boards). The build picks one; there are no virtual calls.
//
// One error idiom: a call that can fail returns core::Status, and the caller
// must look at it ([[nodiscard]]). What each failure means for the cycle is
// decided here, once, and done by firmware/controller_loop.cpp:
//
//   ReadJoints     not kOk: the joints are unknown. CycleInput::measured_valid
//                  is false; the core latches kSensorFault and holds.
//   ReadOperator   not kOk: the operator's link is lost. command_valid is
//                  false; the core latches kOperatorFault and holds.
//   WriteSetpoints not kOk: the setpoints may not have reached the valves,
//                  which may then be anywhere. The loop commands the safe
//                  state at once, latches kOutputFault (the output stage is
//                  hardware the controller can no longer trust), logs it, and
//                  holds for the rest of the run: no acknowledgement clears
//                  it, since nothing proves the output path works again.
//   SendTelemetry  not kOk: the record is lost. The loop counts the losses,
//                  logs the first and the total at the end, and carries on:
//                  telemetry is a diagnostic channel, not a safety function,
//                  so the machine's motion never depends on it.
//   Init           not kOk: the backend is not as configured (a rejected run
//                  script). The loop logs it and latches kConfigInvalid, a
//                  boot fault: motion stays disabled until a restart.
//
// CommandSafeState has no failure to report: it is the last resort, which a
// backend must make work without the path that may have failed.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/controller_config.hpp"
#include "core/cycle/cycle_types.hpp"
#include "core/status.hpp"

namespace hal {

// Bring up clocks, timers, UART and sensors. Called once, first.
[[nodiscard]] core::Status Init();

// The table image: its bytes and size. On a board it is the dedicated flash
// section; on the host, a file loaded at start-up.
const std::uint8_t* TableImage(std::size_t& size_bytes);

// The machine identity this controller is built or configured for.
std::uint32_t ExpectedMachineId();

// Site- or run-specific settings on top of core::DefaultControllerConfig()
// (for example k and the period from a run script).
void AdjustControllerConfig(core::ControllerConfig& config);

// Joint sensors. Not kOk when a reading is unavailable; `out` may still hold
// what the device gave (telemetry records it), but nothing acts on it.
[[nodiscard]] core::Status ReadJoints(core::JointAngles& out);

// The operator's joystick. Not kOk when the link is lost; `out` as above.
[[nodiscard]] core::Status ReadOperator(core::OperatorCommand& out);

// The measured cost of core::Step (on the boards the CST line after each
// TLM line, and the STEP COST summary; tools/firmware_report.sh reads them).
// The loop begins it right after the last read before the step and ends it
// right before the first write after it. No-ops where nothing is measured.
void StepCostBegin();
void StepCostEnd();

// Joint setpoints for the valves' position loops.
[[nodiscard]] core::Status WriteSetpoints(const core::JointAngles& setpoints);

// Hold every joint (valves centred); used by the safe state and faults.
void CommandSafeState();

// Block until the next period boundary; returns that boundary's time in µs.
std::uint64_t WaitForNextCycle();

// Serve the watchdog, once per cycle. Windowed on the boards: the window
// opens when WaitForNextCycle has returned the cycle's boundary, so a second
// kick in one cycle is a fault (the run ends as on the watchdog's expiry).
// The controller loop kicks only after the cycle's program flow checked out
// (firmware/program_flow.hpp).
void KickWatchdog();

// One telemetry record of the cycle.
[[nodiscard]] core::Status SendTelemetry(const core::TelemetryRecord& record);

// One line of human-readable text (the UART on a board, stderr on the host).
void Log(const char* text);

// False when the run should end (the scenario is over, or a test's cycle
// budget is spent). A real machine never stops.
bool KeepRunning();

}  // namespace hal
