// The hardware boundary, as a link-time facade (in the way Pigweed's
// pw_sys_io works): this header declares the functions, and exactly one
// backend defines them: hal/host/ (the simulated excavator) or hal/mps2/
// (the QEMU boards). The build picks one; there are no virtual calls.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/controller_config.hpp"
#include "core/cycle/cycle_types.hpp"
#include "core/status.hpp"

namespace hal {

// Bring up clocks, timers, UART and sensors. Called once, first.
core::Status Init();

// The table image: its bytes and size. On a board it is the dedicated flash
// section; on the host, a file loaded at start-up.
const std::uint8_t* TableImage(std::size_t& size_bytes);

// The machine identity this controller is built or configured for.
std::uint32_t ExpectedMachineId();

// Site- or run-specific settings on top of core::DefaultControllerConfig()
// (for example k and the period from a run script).
void AdjustControllerConfig(core::ControllerConfig& config);

// Joint sensors. False when a reading is unavailable or implausible.
bool ReadJoints(core::JointAngles& out);

// The operator's joystick. False when the link is lost.
bool ReadOperator(core::OperatorCommand& out);

// Joint setpoints for the valves' position loops.
void WriteSetpoints(const core::JointAngles& setpoints);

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

void SendTelemetry(const core::TelemetryRecord& record);

// One line of human-readable text (the UART on a board, stderr on the host).
void Log(const char* text);

// False when the run should end (the scenario is over, or a test's cycle
// budget is spent). A real machine never stops.
bool KeepRunning();

}  // namespace hal
