#include "core/cycle/safe_state.hpp"

#include "core/kinematics/joint_range.hpp"

namespace core::cycle {
namespace {

bool InRange(std::int16_t axis) { return axis >= -kStickFull && axis <= kStickFull; }

bool CommandPlausible(const OperatorCommand& c) {
  return InRange(c.reach) && InRange(c.swing) && InRange(c.lift) && InRange(c.curl);
}

// Measured joints must lie inside the limits, with a margin for sensor noise,
// along each range (joint_range.hpp): a bucket read a hair past -180° is
// just past its limit, not at +179.9°.
bool JointsPlausible(const ExcavatorParams& p, const JointAngles& q) {
  constexpr std::int64_t kMargin = std::int64_t{1} << 24;  // 1.4°
  for (std::uint32_t j = 0; j < kJointCount; ++j) {
    const JointRange r = RangeOf(p, j);
    if (r.whole_turn) continue;
    const std::int64_t u = OffsetInRange(r, q.q[j]);
    if (u < r.lo_offset - kMargin || u > r.hi_offset + kMargin) return false;
  }
  return true;
}

}  // namespace

void LatchInputFaults(const ExcavatorParams& p, const ControllerConfig& config, const CycleInput& in,
                      ControllerState& state) {
  if (!in.measured_valid || !JointsPlausible(p, in.measured)) LatchFault(state, FaultCode::kSensorFault);
  // Rate, stuck, tracking: against the setpoint the plant was driven to (none after a hold).
  if (CheckSensorPlausibility(p, config.sensor, config.period_us, state.have_setpoint ? &state.last_setpoint : nullptr,
                              in.measured_valid ? &in.measured : nullptr, state.sensor) != SensorVerdict::kPlausible) {
    LatchFault(state, FaultCode::kSensorFault);
  }
  // The link first: a command that did not arrive, or came over a link that
  // fails, is no command to act on, whatever its values.
  if (in.link.state == link::LinkState::kTimedOut) {
    LatchFault(state, FaultCode::kLinkTimeout);
  } else if (in.link.state != link::LinkState::kOk) {
    LatchFault(state, FaultCode::kLinkDegraded);
  } else if (!CommandPlausible(in.command)) {
    LatchFault(state, FaultCode::kOperatorFault);
  }
}

void HoldInSafeState(const ExcavatorParams& p, const ControllerConfig& config, const CycleInput& in,
                     const ClearanceReport& measured, ControllerState& state, CycleOutput& out) {
  out.setpoint = in.measured;
  out.motion_enabled = false;
  state.status = CycleStatus::kSafeState;
  const bool clearable = !IsBootFault(state.latched_fault) && in.measured_valid &&
                         in.link.state == link::LinkState::kOk && CommandPlausible(in.command) &&
                         JointsPlausible(p, in.measured) && measured.manipulator_um >= config.clearance_fault_um &&
                         measured.self_um >= config.clearance_fault_um;
  if (clearable && in.command.acknowledge) {
    if (AtNeutral(in.command)) {
      state.latched_fault = FaultCode::kNone;
      state.have_setpoint = false;
      state.status = CycleStatus::kRunning;
    } else {
      state.status = CycleStatus::kAwaitingNeutral;
    }
  }
  out.status = state.status;
}

}  // namespace core::cycle
