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
//   ReceiveOperatorFrame
//                  kUnavailable: no frame is waiting (the normal end of a
//                  cycle's reads). Any other failure: the transport lost or
//                  damaged what it carried (a socket error, a UART overrun);
//                  the loop counts it as a corrupt frame, so the link's
//                  degraded detection and its timeout decide, as for any
//                  frame that did not arrive whole (core/link/link_monitor.hpp).
//   WriteSetpoints not kOk: the setpoints may not have reached the valves,
//                  which may then be anywhere. The loop commands the safe
//                  state at once, latches kOutputFault (the output stage is
//                  hardware the controller can no longer trust), logs it, and
//                  holds for the rest of the run: no acknowledgement clears
//                  it, since nothing proves the output path works again.
//   SendTelemetry, SendReturnFrame
//                  not kOk: the record is lost. The loop counts the losses,
//                  logs the first and the total at the end, and carries on:
//                  telemetry is a diagnostic channel, not a safety function,
//                  so the machine's motion never depends on it.
//   SendIncursion  not kOk: the entry's line is lost; counted and reported
//                  like telemetry (the log is a record, not a safety function).
//   Init           not kOk: the backend is not as configured (a rejected run
//                  script). The loop logs it and latches kConfigInvalid, a
//                  boot fault: motion stays disabled until a restart.
//
// CommandSafeState has no failure to report: it is the last resort, which a
// backend must make work without the path that may have failed. Nor has
// SetWarningOutput: a lamp register write (the boards) or a record (the host).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/controller_config.hpp"
#include "core/cycle/cycle_types.hpp"
#include "core/cycle/incursion_log.hpp"
#include "core/cycle/warning_zones.hpp"
#include "core/link/link_frame.hpp"
#include "core/link/link_monitor.hpp"
#include "core/link/operator_link.hpp"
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

// The operator link's settings for this run on top of the defaults: the
// operator station's ID, the timeout and the longest acceptable delay (from
// the run script). The loop sets the destination, this machine's ID.
void AdjustLinkConfig(core::link::LinkConfig& config);

// The next operator frame the transport holds, one per call: its bytes into
// `buffer` and their count into `size`; a longer frame arrives cut to the
// buffer, which the decoder refuses by its size. The transport is a black
// channel: nothing it delivers is trusted (core/link/operator_link.hpp).
// The loop calls it at most core::link::kMaxFramesPerCycle times a cycle.
[[nodiscard]] core::Status ReceiveOperatorFrame(std::uint8_t (&buffer)[core::link::kReceiveBufferBytes],
                                                std::size_t& size);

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

// The cycle's return frame to the operator station (the same transport as
// the command frames; a scripted run keeps it for its log or drops it).
[[nodiscard]] core::Status SendReturnFrame(const std::uint8_t (&frame)[core::link::kReturnFrameBytes]);

// The warning output (a buzzer or lamp): the most severe zone of any link
// this cycle (core/cycle/warning_zones.hpp), once per cycle after its
// telemetry. The boards drive the FPGA's user LEDs (bit 0 warning, bit 1
// stop) and print "OUT ..." when the output changes, as read back from the
// register; the host records it the same way (hal/common/zone_lines.hpp).
void SetWarningOutput(core::Zone zone);

// One finished entry of the incursion log (core/cycle/incursion_log.hpp) as
// an "INC ..." line beside the telemetry; `overflow` is the log's overflow
// counter. The loop sends at most one a cycle, and the rest at the run's end.
[[nodiscard]] core::Status SendIncursion(const core::IncursionEntry& entry, std::uint32_t overflow);

// One line of human-readable text (the UART on a board, stderr on the host).
void Log(const char* text);

// False when the run should end (the scenario is over, or a test's cycle
// budget is spent). A real machine never stops.
bool KeepRunning();

}  // namespace hal
