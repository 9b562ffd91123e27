// The cycle's writes to the HAL, and what the loop does when one fails
// (the contract is in hal/include/hal/hal.hpp): a setpoint write that fails
// holds the machine for the rest of the run; telemetry that cannot be sent
// is counted and reported, and never stops the cycle.
#pragma once

#include <cstdint>

#include "core/cycle/controller.hpp"

namespace firmware {

// What the loop remembers of failed writes during one run.
struct OutputFailures {
  bool setpoints_failed;             // a setpoint write failed: held to the end of the run
  std::uint32_t telemetry_lost;      // records that could not be sent (saturates)
  std::uint32_t return_frames_lost;  // return frames to the operator station that could not be sent (saturates)
  std::uint32_t incursions_lost;     // incursion log lines that could not be sent (saturates)
};

// Before the step: after a failed setpoint write the machine stays held,
// whatever the operator acknowledges.
void HoldAfterSetpointFailure(const OutputFailures& failures, core::ControllerState& state);

// The step's output: its setpoints while motion is enabled, else the safe
// state. A write that fails commands the safe state at once and latches
// kOutputFault, reported once; from then on every cycle holds, and its
// telemetry record says so even in a cycle whose acknowledgement the step
// accepted.
void WriteOutput(core::CycleOutput& out, core::ControllerState& state, OutputFailures& failures);

// The cycle's telemetry record. The first loss is reported, every one counted.
void SendTelemetryRecord(const core::TelemetryRecord& record, OutputFailures& failures);

// At the end of a run with lost records: how many.
void ReportTelemetryLoss(const OutputFailures& failures);

}  // namespace firmware
