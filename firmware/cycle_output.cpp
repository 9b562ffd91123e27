#include "firmware/cycle_output.hpp"

#include "hal/common/text_line.hpp"
#include "hal/hal.hpp"

namespace firmware {

void HoldAfterSetpointFailure(const OutputFailures& failures, core::ControllerState& state) {
  if (failures.setpoints_failed) core::LatchFault(state, core::FaultCode::kOutputFault);
}

void WriteOutput(core::CycleOutput& out, core::ControllerState& state, OutputFailures& failures) {
  if (out.motion_enabled && !failures.setpoints_failed) {
    const core::Status written = hal::WriteSetpoints(out.setpoint);
    if (written == core::Status::kOk) return;
    failures.setpoints_failed = true;
    hal::Log(hal::TextLine()
                 .Text("FAULT setpoint write failed in cycle ")
                 .Dec(out.telemetry.cycle)
                 .Text(" (")
                 .Text(core::StatusName(written))
                 .Text("): safe state commanded and latched as output_fault; motion disabled until restart")
                 .c_str());
  }
  // After a failed write the valves may hold this setpoint, the last one or
  // neither: centred now, before anything else.
  hal::CommandSafeState();
  if (!failures.setpoints_failed) return;
  // Latched again over an acknowledgement the step accepted, and the record,
  // sent after this, says so.
  core::LatchFault(state, core::FaultCode::kOutputFault);
  out.motion_enabled = false;
  out.status = state.status;
  out.telemetry.status = state.status;
  out.telemetry.fault = state.latched_fault;
}

void SendTelemetryRecord(const core::TelemetryRecord& record, OutputFailures& failures) {
  const core::Status sent = hal::SendTelemetry(record);
  if (sent == core::Status::kOk) return;
  if (failures.telemetry_lost == 0) {
    hal::Log(hal::TextLine()
                 .Text("telemetry lost in cycle ")
                 .Dec(record.cycle)
                 .Text(" (")
                 .Text(core::StatusName(sent))
                 .Text("); the cycle goes on, further losses are counted")
                 .c_str());
  }
  if (failures.telemetry_lost != UINT32_MAX) ++failures.telemetry_lost;
}

void ReportTelemetryLoss(const OutputFailures& failures) {
  if (failures.telemetry_lost != 0) {
    hal::Log(hal::TextLine().Text("telemetry lost: ").Dec(failures.telemetry_lost).Text(" records not sent").c_str());
  }
  if (failures.incursions_lost != 0) {
    hal::Log(hal::TextLine().Text("incursion lines lost: ").Dec(failures.incursions_lost).Text(" not sent").c_str());
  }
  if (failures.return_frames_lost != 0) {
    hal::Log(hal::TextLine()
                 .Text("return frames lost: ")
                 .Dec(failures.return_frames_lost)
                 .Text(" not sent to the operator station")
                 .c_str());
  }
}

}  // namespace firmware
