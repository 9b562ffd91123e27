// The safe state's rules (method §1): which inputs latch a fault, how the
// step holds the machine while one is latched, and when the operator may
// clear it. The step's own parts, used by core/cycle/controller.cpp only.
#pragma once

#include "core/cycle/controller.hpp"

namespace core::cycle {

// Faults found at boot: no acknowledgement clears them, and the cycle reads
// nothing with tables or a configuration it cannot trust.
constexpr bool IsBootFault(FaultCode code) {
  return code == FaultCode::kTablesInvalid || code == FaultCode::kConfigInvalid;
}

// This cycle's sensor and operator inputs: unreadable, out of range or
// implausible joints latch kSensorFault, a lost or out-of-range command
// kOperatorFault. Updates the sensor checks' state whatever they find.
void LatchInputFaults(const ExcavatorParams& p, const ControllerConfig& config, const CycleInput& in,
                      ControllerState& state);

// Hold at the measured joints with motion disabled. An acknowledgement
// clears the latched fault once the joystick is at neutral, when the fault
// is not a boot fault, the inputs are plausible and the measured
// configuration (`measured`, the monitor's report) is clear of the fault
// threshold.
void HoldInSafeState(const ExcavatorParams& p, const ControllerConfig& config, const CycleInput& in,
                     const ClearanceReport& measured, ControllerState& state, CycleOutput& out);

}  // namespace core::cycle
