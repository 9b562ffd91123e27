// The controller step (method §1, §4): a pure function of the measured
// joints, the operator's command, the time, the tables and its own state.
// It returns joint setpoints, a status and one telemetry record. Host and
// target run exactly this code.
#pragma once

#include <cstdint>

#include "core/clearance/evaluator.hpp"
#include "core/cycle/controller_config.hpp"
#include "core/cycle/cycle_types.hpp"
#include "core/cycle/work_budget.hpp"
#include "core/cycle/sensor_plausibility.hpp"
#include "core/filter/filter.hpp"
#include "core/kinematics/excavator_kinematics.hpp"
#include "core/kinematics/excavator_params.hpp"
#include "core/tables/tables_view.hpp"

namespace core {

// Everything the step remembers between cycles. Statically allocated by the
// caller; no heap.
struct ControllerState {
  std::uint32_t cycle;
  FaultCode latched_fault;
  CycleStatus status;
  bool have_setpoint;
  JointAngles last_setpoint;
  // f_r at last_setpoint, as the last cycle computed it: exactly what this
  // cycle would compute again when it starts from that setpoint.
  ClearanceReport last_setpoint_clearance;
  // FK(last_setpoint), as the last cycle computed it: the same reuse.
  ExcavatorPoses last_setpoint_poses;
  // The map and the image's model with the configured modes, bound at init:
  // the cycle's clearance passes are culled (core/clearance/cluster_bounds.hpp),
  // with decisions exact below k, and unmoved links are not read again.
  ClearanceEvaluator clearance;
  // Per joint: an upper bound on the distance from the joint's axis to any
  // sphere centre it moves (µm), for the no-tunnelling bound.
  std::int32_t joint_reach_um[kJointCount];
  SensorPlausibilityState sensor;
  FilterWorkspace workspace;
  // The cycle's work budget (core/cycle/work_budget.hpp), fixed at init, and
  // a decision it deferred, continued by the next cycle.
  std::uint32_t work_budget;
  PendingDecision pending;
  FilterProgress filter_progress;
};

// Documented worst case of voxel reads per cycle: the filter's bound plus
// one read per sphere for the measured-configuration monitor.
// The default rule's bound is the larger, so it holds for either rule.
// An approach band (ControllerConfig::approach_band_um > 0) adds its pass;
// curl in contact (ControllerConfig::curl_in_contact) doubles the re-checks.
std::uint32_t MaxVoxelReadsPerCycle(const ManipulatorModel& model, SlideRule slide = SlideRule::kMaskThenTangent,
                                    bool approach_band = false, bool curl_in_contact = false);

// Upper bound on any sphere centre's displacement (µm) when the joints move
// from `from` to `to`: sum over joints of |Δθ| (rad) * joint_reach_um.
std::int64_t SphereStepBoundUm(const ControllerState& state, const JointAngles& from, const JointAngles& to);

// Validates the tables for control (kinematics present, links match) and the
// configuration (ValidateControllerConfig), and clears the state. The state
// keeps views into the tables (map, spheres): Step must be given the same
// tables. Tables that cannot drive an excavator latch kTablesInvalid and return
// kFailedPrecondition; a configuration out of range latches kConfigInvalid
// and returns kInvalidArgument. Both hold the machine for good.
Status InitController(const TablesView& tables, const ControllerConfig& config, ControllerState& state);

struct CycleInput {
  JointAngles measured;
  bool measured_valid;
  // The command of the last good operator frame; acted on only while the
  // link is ok (link.state), since a timed-out or degraded link latches a fault.
  OperatorCommand command;
  link::LinkReport link;
  std::uint64_t time_us;
};

struct CycleOutput {
  JointAngles setpoint;
  bool motion_enabled;  // false: hold (safe state)
  CycleStatus status;
  TelemetryRecord telemetry;
  // The cycle's work in the work budget's units (core/cycle/work_budget.hpp):
  // the monitor, the band and the filter; not sent, for tests and benches.
  std::uint64_t work_units;
};

// One control cycle. Worst-case work: see docs/cycle-budget.md and
// MaxVoxelReadsPerCycle().
void Step(const TablesView& tables, const ControllerConfig& config, ControllerState& state, const CycleInput& in,
          CycleOutput& out);

// Latch a fault from outside the step (boot validation, CPU fault handlers).
void LatchFault(ControllerState& state, FaultCode code);

}  // namespace core
