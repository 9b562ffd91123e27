// The step's telemetry record: what every cycle reports, whether it held the
// machine or filtered a command. The step's own parts, used by
// core/cycle/controller.cpp only.
#pragma once

#include <cstdint>

#include "core/clearance/clearance.hpp"
#include "core/cycle/controller.hpp"

namespace core::cycle {

// Cycle number, time, inputs; the outcome "stuck" and an empty Λ until the
// filter says otherwise.
void StartTelemetry(std::uint32_t cycle, const CycleInput& in, TelemetryRecord& t);

// A held cycle: the latched fault, the hold's setpoint, and the monitor's
// clearances and work (zero after a boot fault, which reads nothing).
void WriteHeldTelemetry(const ControllerState& state, const CycleOutput& out, const ClearanceReport& measured,
                        const WorkCounter& monitor, std::uint32_t monitor_passes, TelemetryRecord& t);

// A filtered cycle: the command before and after the filter, the accepted
// clearances, and the work of the filter and the monitor together.
void WriteFilteredTelemetry(const Vec3Um& commanded_um, const FilterResult& f, const CycleOutput& out,
                            const WorkCounter& monitor, std::uint32_t monitor_passes, TelemetryRecord& t);

// Every link's zone (core/cycle/warning_zones.hpp) from the clearances just
// written; all unknown after a boot fault, which computed none.
void WriteZones(const ControllerConfig& config, const ControllerState& state, TelemetryRecord& t);

}  // namespace core::cycle
