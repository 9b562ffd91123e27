// The data that crosses the controller step (method §1): what the HAL reads,
// what the core returns, and what goes out as telemetry.
#pragma once

#include <cstdint>

#include "core/filter/filter.hpp"
#include "core/fixed/angle.hpp"
#include "core/fixed/length.hpp"
#include "core/kinematics/excavator_params.hpp"
#include "core/link/link_state.hpp"

namespace core {

// Measured or commanded joint angles: swing, boom, stick, bucket.
struct JointAngles {
  BinaryAngle q[kJointCount];

  friend constexpr bool operator==(const JointAngles&, const JointAngles&) = default;
};

// Full joystick deflection on each axis.
inline constexpr std::int16_t kStickFull = 1000;

// The operator's joystick, each axis in [-kStickFull, kStickFull]
// (per-mille of full deflection), in cylindrical coordinates about the swing
// axis at the bucket (method §4): reach out (+) / in, swing left (+, counter-
// clockwise seen from above) / right, lift up (+) / down, curl in (+) / out.
struct OperatorCommand {
  std::int16_t reach;
  std::int16_t swing;
  std::int16_t lift;
  std::int16_t curl;
  bool acknowledge;  // the fault-acknowledge button

  friend constexpr bool operator==(const OperatorCommand&, const OperatorCommand&) = default;
};

constexpr bool AtNeutral(const OperatorCommand& c) {
  return c.reach == 0 && c.swing == 0 && c.lift == 0 && c.curl == 0;
}

// Why the machine is, or is not, moving this cycle.
enum class CycleStatus : std::uint8_t {
  kRunning = 0,      // command filtered and applied
  kJointLimited,     // applied, but clipped at a joint limit
  kSafeState,        // latched fault: zero motion until acknowledged at neutral
  kAwaitingNeutral,  // acknowledged, waiting for the joystick to return to neutral
};

// Fault codes latched into the safe state; reported on telemetry.
enum class FaultCode : std::uint8_t {
  kNone = 0,
  kTablesInvalid,  // the table image failed validation at boot, or the run-time ROM test
  kSensorFault,    // joint sensors unreadable or out of range
  kOperatorFault,  // operator command out of range
  kCycleOverrun,   // the cycle missed its period
  kHardFault,      // a CPU fault handler ran
  kClearanceLost,  // measured configuration far below k (beyond noise)
  kWatchdog,
  kProgramFlow,    // the cycle missed, repeated or reordered a checkpoint (firmware/program_flow.hpp)
  kConfigInvalid,  // the controller's configuration failed validation at boot (ValidateControllerConfig)
  kOutputFault,    // a setpoint write failed: the valves' state is unknown (firmware/cycle_output.hpp)
  kLinkTimeout,    // no good operator frame for the link's timeout (core/link/link_monitor.hpp)
  kLinkDegraded,   // too many bad operator frames lately (core/link/link_monitor.hpp)
};

const char* FaultCodeName(FaultCode code);
const char* CycleStatusName(CycleStatus status);

// One record per cycle. Fixed size, integers only, so host and target emit
// byte-identical telemetry for the same inputs.
struct TelemetryRecord {
  std::uint32_t cycle;
  std::uint64_t time_us;
  JointAngles measured;
  JointAngles setpoint;
  OperatorCommand command;
  Vec3Um commanded_um;  // ΔX_I: operator command as a Cartesian bucket translation
  Vec3Um filtered_um;   // ΔX after the filter
  std::int32_t link_clearance_um[kMaxLinks];
  std::int32_t manipulator_clearance_um;
  FilterOutcome outcome;
  LambdaMask lambda;
  CycleStatus status;
  FaultCode fault;
  std::uint32_t voxel_reads;
  std::uint32_t contact_spheres;
  std::uint8_t clearance_passes;  // whole-manipulator clearance passes this cycle, the monitor's included
  link::LinkReport link;          // the operator link as this cycle saw it
  // Fractional λ's s in thousandths (core/filter/approach_band.hpp): 1000
  // when nothing was slowed.
  std::uint16_t approach_scale;
  // Each link's zone (core/cycle/warning_zones.hpp): link l in bits 2l .. 2l + 1.
  std::uint16_t link_zones;
  // Self-collision (core/clearance/self_clearance.hpp): the minimum over the
  // configured link pairs of the reported configuration, and its pair's
  // triangular index; INT32_MAX and 0xFF with no pairs.
  std::int32_t self_clearance_um;
  std::uint8_t self_pair;
};

}  // namespace core
