#include "core/cycle/step_telemetry.hpp"

#include "core/cycle/safe_state.hpp"
#include "core/cycle/warning_zones.hpp"

namespace core::cycle {
namespace {

void FillClearances(TelemetryRecord& t, const ClearanceReport& c) {
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) t.link_clearance_um[l] = c.link_um[l];
  t.manipulator_clearance_um = c.manipulator_um;
  t.self_clearance_um = c.self_um;
  t.self_pair = c.self_pair;
}

}  // namespace

void StartTelemetry(std::uint32_t cycle, const CycleInput& in, TelemetryRecord& t) {
  t.cycle = cycle;
  t.time_us = in.time_us;
  t.measured = in.measured;
  t.command = in.command;
  t.link = in.link;
  t.approach_scale = kApproachScaleFull;
  t.self_clearance_um = 0x7FFFFFFF;  // no self pair
  t.self_pair = 0xFF;
  t.outcome = FilterOutcome::kStuck;
  t.lambda = LambdaMask{};
}

void WriteHeldTelemetry(const ControllerState& state, const CycleOutput& out, const ClearanceReport& measured,
                        const WorkCounter& monitor, std::uint32_t monitor_passes, TelemetryRecord& t) {
  t.fault = state.latched_fault;
  t.status = state.status;
  t.setpoint = out.setpoint;
  FillClearances(t, measured);
  t.voxel_reads = monitor.voxel_reads;
  t.clearance_passes = static_cast<std::uint8_t>(monitor_passes);
}

void WriteFilteredTelemetry(const Vec3Um& commanded_um, const FilterResult& f, const CycleOutput& out,
                            const WorkCounter& monitor, std::uint32_t monitor_passes, TelemetryRecord& t) {
  t.commanded_um = commanded_um;
  t.setpoint = out.setpoint;
  t.filtered_um = f.command_um;
  t.outcome = f.outcome;
  t.lambda = f.lambda;
  t.status = out.status;
  t.fault = FaultCode::kNone;
  FillClearances(t, f.accepted);
  t.voxel_reads = f.voxel_reads + monitor.voxel_reads;
  t.contact_spheres = f.contact_spheres;
  t.clearance_passes = static_cast<std::uint8_t>(f.clearance_passes + monitor_passes);  // <= 6
}

void WriteZones(const ControllerConfig& config, const ControllerState& state, TelemetryRecord& t) {
  t.link_zones = IsBootFault(state.latched_fault) ? kAllZonesUnknown
                                                  : PackZones(t.link_clearance_um, config.k_um, config.warning_band_um);
}

}  // namespace core::cycle
