#include "core/cycle/cycle_types.hpp"

namespace core {

const char* FaultCodeName(FaultCode code) {
  switch (code) {
    case FaultCode::kNone: return "none";
    case FaultCode::kTablesInvalid: return "tables_invalid";
    case FaultCode::kSensorFault: return "sensor_fault";
    case FaultCode::kOperatorFault: return "operator_fault";
    case FaultCode::kCycleOverrun: return "cycle_overrun";
    case FaultCode::kHardFault: return "hard_fault";
    case FaultCode::kClearanceLost: return "clearance_lost";
    case FaultCode::kWatchdog: return "watchdog";
    case FaultCode::kConfigInvalid: return "config_invalid";
    case FaultCode::kOutputFault: return "output_fault";
    case FaultCode::kProgramFlow: return "program_flow";
    case FaultCode::kLinkTimeout: return "link_timeout";
    case FaultCode::kLinkDegraded: return "link_degraded";
  }
  return "unknown";
}

const char* CycleStatusName(CycleStatus status) {
  switch (status) {
    case CycleStatus::kRunning: return "running";
    case CycleStatus::kJointLimited: return "joint_limited";
    case CycleStatus::kSafeState: return "safe_state";
    case CycleStatus::kAwaitingNeutral: return "awaiting_neutral";
  }
  return "unknown";
}

}  // namespace core
