#include "core/cycle/controller.hpp"

#include "core/clearance/evaluator.hpp"
#include "core/fixed/fixed_math.hpp"
#include "core/kinematics/excavator_kinematics.hpp"

namespace core {
namespace {

constexpr std::int64_t kUsPerS = 1000000;
constexpr std::int32_t kSlideBackOffUm = 4;

// Per-cycle increment of a rate, for a deflection in per-mille.
std::int64_t Increment(std::int64_t rate_per_s, std::int16_t deflection, std::uint32_t period_us) {
  return fx::DivRound(rate_per_s * deflection * static_cast<std::int64_t>(period_us), kUsPerS * kStickFull);
}

bool InRange(std::int16_t axis) { return axis >= -kStickFull && axis <= kStickFull; }

// Faults found at boot: no acknowledgement clears them, and the cycle reads
// nothing with tables or a configuration it cannot trust.
bool IsBootFault(FaultCode code) { return code == FaultCode::kTablesInvalid || code == FaultCode::kConfigInvalid; }

bool CommandPlausible(const OperatorCommand& c) {
  return InRange(c.reach) && InRange(c.swing) && InRange(c.lift) && InRange(c.curl);
}

// Measured joints must lie inside the limits, with a margin for sensor noise.
bool JointsPlausible(const ExcavatorParams& p, const JointAngles& q) {
  constexpr std::int64_t kMargin = std::int64_t{1} << 24;  // 1.4°
  for (std::uint32_t j = 0; j < kJointCount; ++j) {
    if (q.q[j].raw < std::int64_t{p.joint_min[j].raw} - kMargin) return false;
    if (q.q[j].raw > std::int64_t{p.joint_max[j].raw} + kMargin) return false;
  }
  return true;
}

std::int32_t MulQ30(std::int32_t a_um, std::int32_t q30) { return fx::MulShiftRound(a_um, q30, kQ30Bits); }

std::int32_t MaxSphereNormUm(const LinkModel& link) {
  std::int32_t m = 0;
  for (std::uint32_t s = 0; s < link.sphere_count; ++s) {
    m = fx::Max(m, static_cast<std::int32_t>(NormCeilUm(link.spheres[s].centre_um)));
  }
  return m;
}

// What the filter's pose provider needs, and what it leaves behind.
struct MotionContext {
  const ExcavatorParams* params;
  const ControllerConfig* config;
  const ControllerState* state;
  JointAngles reference;
  Vec3Um teeth_um;
  BinaryAngle attitude;
  BinaryAngle heading;
  BinaryAngle curl_step;
  Vec3Um command;  // ΔX_I, to tell which components a slide removed
  // Results of the most recent call: the filter's accepted candidate is
  // always its last call.
  JointAngles last_q;
  bool last_clipped;
  ExcavatorPoses last_poses;  // FK(last_q)

  // In a slide, a component the filter removed becomes a back-off of
  // kSlideBackOffUm away from the obstacle instead of an exact 0. Why: the
  // IK/FK round trip moves spheres by a few µm, and a sphere resting exactly
  // on a voxel face would drop into the next voxel, whose code is ρ/δ steps
  // lower, and fail the re-check: the bucket would freeze on the stencil.
  // The back-off is imperceptible, points away from the obstacle, and the
  // filter's re-check still judges the configuration it produces.
  Vec3Um SlideBackOff(const Vec3Um& kept) const {
    auto axis = [](std::int32_t kept_c, std::int32_t commanded_c) {
      if (kept_c != 0 || commanded_c == 0) return std::int32_t{0};
      return commanded_c > 0 ? -kSlideBackOffUm : kSlideBackOffUm;
    };
    return {axis(kept.x, command.x), axis(kept.y, command.y), axis(kept.z, command.z)};
  }

  bool operator()(const Vec3Um& translation_um, bool with_rotation, PoseUm* out) {
    BinaryAngle att = attitude;
    Vec3Um target = Add(teeth_um, translation_um);
    if (!with_rotation) target = Add(target, SlideBackOff(translation_um));
    if (with_rotation && curl_step.raw != 0) {
      // Curl turns the bucket about its pin: the teeth swing on a circle of
      // radius L3 in the arm plane while the pin stays.
      att = AddWrap(attitude, curl_step);
      const SinCosQ30 now = SinCos(attitude);
      const SinCosQ30 next = SinCos(att);
      const std::int32_t l3 = params->bucket_length_um;
      const Vec3Um swing_of_teeth =
          CylindricalToCartesian(heading, fx::SubSat(MulQ30(l3, next.cos_q30), MulQ30(l3, now.cos_q30)), 0,
                                 fx::SubSat(MulQ30(l3, next.sin_q30), MulQ30(l3, now.sin_q30)));
      target = Add(target, swing_of_teeth);
    }
    const IkResult ik = InverseKinematics(*params, target, att, reference);
    if (ik.status == IkStatus::kUnreachable) return false;
    JointAngles q = ik.q;
    bool clipped = ik.status == IkStatus::kClipped;
    // Joint rate limits: scale the whole joint step, keeping its direction.
    std::int64_t delta[kJointCount];
    std::int64_t worst_num = 1, worst_den = 1;  // largest |Δθ| / limit, as a fraction
    for (std::uint32_t j = 0; j < kJointCount; ++j) {
      delta[j] = SubWrap(q.q[j], reference.q[j]).raw;
      const std::int64_t limit = fx::Max(
          1, static_cast<std::int32_t>(Increment(params->joint_rate_max_per_s[j].raw, kStickFull, config->period_us)));
      if (fx::Abs64(delta[j]) * worst_den > limit * worst_num) {
        worst_num = fx::Abs64(delta[j]);
        worst_den = limit;
      }
    }
    if (worst_num > worst_den) {
      clipped = true;
      for (std::uint32_t j = 0; j < kJointCount; ++j) {
        const std::int64_t scaled = delta[j] * worst_den / worst_num;  // rounds toward zero: stays within
        q.q[j] = AddWrap(reference.q[j], {static_cast<std::int32_t>(scaled)});
      }
    }
    // No tunnelling: refuse any step that could carry a sphere further than
    // the configured bound (<= k) in one cycle.
    if (SphereStepBoundUm(*state, reference, q) > config->max_sphere_step_um) return false;
    last_poses = ForwardKinematics(*params, q);
    for (std::uint32_t l = 0; l < kExcavatorLinkCount; ++l) out[l] = last_poses.link[l];
    last_q = q;
    last_clipped = clipped;
    return true;
  }
};

void FillClearances(TelemetryRecord& t, const ClearanceReport& c) {
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) t.link_clearance_um[l] = c.link_um[l];
  t.manipulator_clearance_um = c.manipulator_um;
}

}  // namespace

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
    case FaultCode::kProgramFlow: return "program_flow";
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

std::uint32_t MaxVoxelReadsPerCycle(const ManipulatorModel& model, SlideRule slide) {
  const std::uint32_t bucket = model.link_count > kLinkBucket ? model.links[kLinkBucket].sphere_count : 0;
  // Culled passes (monitor, current, candidate, re-checks: one for Λ, three
  // under the tangent rule) may each read one voxel per cluster on top of
  // their spheres.
  const std::uint32_t culled_passes = slide == SlideRule::kPaperMask ? 4 : 6;
  return MaxVoxelReadsPerFilter(model.TotalSpheres(), bucket, slide) + model.TotalSpheres() +
         culled_passes * ClusterCount(model);
}

std::int64_t SphereStepBoundUm(const ControllerState& state, const JointAngles& from, const JointAngles& to) {
  // |Δθ| in binary angle times reach, times 2π / 2^32 (2π rounded up to
  // 6434 / 1024 so the bound stays an upper bound).
  std::int64_t total = 0;
  for (std::uint32_t j = 0; j < kJointCount; ++j) {
    const std::uint64_t d = fx::AbsU32(SubWrap(to.q[j], from.q[j]).raw);
    const std::uint64_t reach = static_cast<std::uint64_t>(state.joint_reach_um[j]);
    // d <= 2^31 and reach < 2^28 (InitController, from the image's ranges):
    // d * reach < 2^59 and the arc < 2^56, far inside 64 bits.
    const std::uint64_t arc = ((d * reach + 0xFFFF) >> 16) * 6434;
    total += static_cast<std::int64_t>((arc + (std::uint64_t{1} << 26) - 1) >> 26);
  }
  return total;
}

Status InitController(const TablesView& tables, const ControllerConfig& config, ControllerState& state) {
  state = ControllerState{};
  state.status = CycleStatus::kRunning;
  if (!tables.has_kinematics || tables.model.link_count != kExcavatorLinkCount) {
    state.latched_fault = FaultCode::kTablesInvalid;
    state.status = CycleStatus::kSafeState;
    return Status::kFailedPrecondition;
  }
  if (ValidateControllerConfig(config) != ConfigFault::kNone) {
    state.latched_fault = FaultCode::kConfigInvalid;
    state.status = CycleStatus::kSafeState;
    return Status::kInvalidArgument;
  }
  ManipulatorModel model = tables.model;
  if (!config.use_image_modes) {
    for (std::uint32_t l = 0; l < kExcavatorLinkCount; ++l) model.links[l].mode = config.link_mode[l];
  }
  state.clearance.Bind(tables.map, model, ClearancePath::kCulledMemo);
  const ExcavatorParams& p = tables.kinematics;
  const std::int32_t house = MaxSphereNormUm(tables.model.links[kLinkHouse]);
  const std::int32_t boom = MaxSphereNormUm(tables.model.links[kLinkBoom]);
  const std::int32_t stick = MaxSphereNormUm(tables.model.links[kLinkStick]);
  const std::int32_t bucket = MaxSphereNormUm(tables.model.links[kLinkBucket]);
  const std::int32_t foot = static_cast<std::int32_t>(NormCeilUm({p.boom_foot_x_um, 0, p.boom_foot_z_um}));
  const std::int32_t l1 = p.boom_length_um, l2 = p.stick_length_um;
  // Triangle inequality along the chain from each joint's axis. No sum can
  // overflow for an image the parser accepts (core/tables/tables_view.hpp):
  // a sphere centre's norm is at most sqrt(3) * 50 m < 87 m, the boom foot's
  // sqrt(2) * 10 m < 15 m, l1 and l2 at most 30 m, so the largest, the
  // swing's foot + l1 + l2 + bucket, is below 161 m < 2^28 um, and int32
  // holds 2147 m.
  state.joint_reach_um[kBucket] = bucket;
  state.joint_reach_um[kStick] = fx::Max(stick, l2 + bucket);
  state.joint_reach_um[kBoom] = fx::Max(fx::Max(boom, l1 + stick), l1 + l2 + bucket);
  state.joint_reach_um[kSwing] =
      fx::Max(fx::Max(house, foot + boom), fx::Max(foot + l1 + stick, foot + l1 + l2 + bucket));
  return Status::kOk;
}

namespace {

// The monitor without a pass: no sphere at the measured joints is further
// than SphereStepBoundUm from where it was at the last setpoint, whose
// clearance the last cycle computed (a lower bound on the true distance
// there), and the true distance is 1-Lipschitz. So
//   true(measured) >= f_r(last setpoint) - SphereStepBoundUm(last setpoint, measured),
// and when that is at least the fault threshold, the clearance-lost check
// passes. While the machine tracks its setpoints (the usual case, contact
// included) this saves the monitor's whole pass; otherwise it runs.
bool MonitorProvenByLastSetpoint(const ControllerState& state, const ControllerConfig& config,
                                 const JointAngles& measured) {
  if (!state.have_setpoint) return false;
  const std::int64_t moved_um = SphereStepBoundUm(state, state.last_setpoint, measured);
  return std::int64_t{state.last_setpoint_clearance.manipulator_um} - moved_um >= config.clearance_fault_um;
}

}  // namespace

void LatchFault(ControllerState& state, FaultCode code) {
  if (state.latched_fault == FaultCode::kNone) state.latched_fault = code;
  state.status = CycleStatus::kSafeState;
  state.have_setpoint = false;
}

void Step(const TablesView& tables, const ControllerConfig& config, ControllerState& state, const CycleInput& in,
          CycleOutput& out) {
  out = CycleOutput{};
  TelemetryRecord& t = out.telemetry;
  t.cycle = state.cycle++;
  t.time_us = in.time_us;
  t.measured = in.measured;
  t.command = in.command;
  t.outcome = FilterOutcome::kStuck;
  t.lambda = LambdaMask{};
  const ExcavatorParams& p = tables.kinematics;
  WorkCounter monitor;

  if (!IsBootFault(state.latched_fault)) {
    if (!in.measured_valid || !JointsPlausible(p, in.measured)) LatchFault(state, FaultCode::kSensorFault);
    // Rate, stuck, tracking: against the setpoint the plant was driven to (none after a hold).
    if (CheckSensorPlausibility(
            p, config.sensor, config.period_us, state.have_setpoint ? &state.last_setpoint : nullptr,
            in.measured_valid ? &in.measured : nullptr, state.sensor) != SensorVerdict::kPlausible) {
      LatchFault(state, FaultCode::kSensorFault);
    }
    if (!in.command_valid || !CommandPlausible(in.command)) LatchFault(state, FaultCode::kOperatorFault);
  }

  ClearanceReport measured{};
  std::uint32_t monitor_passes = 0;
  if (state.latched_fault == FaultCode::kNone && MonitorProvenByLastSetpoint(state, config, in.measured)) {
    // Nothing to read: the measured configuration is proven clear of the
    // fault threshold, and `measured` is not used on this path.
  } else if (!IsBootFault(state.latched_fault)) {
    const ExcavatorPoses now = ForwardKinematics(p, in.measured);
    monitor_passes = 1;
    // Culled: exact below the fault threshold and k (telemetry), lower bounds above.
    state.clearance.Manipulator(now.link, fx::Max(config.k_um, config.clearance_fault_um), measured, monitor);
    if (state.latched_fault == FaultCode::kNone && measured.manipulator_um < config.clearance_fault_um) {
      LatchFault(state, FaultCode::kClearanceLost);
    }
  }

  // Safe state: hold, until acknowledged with the joystick at neutral.
  if (state.latched_fault != FaultCode::kNone) {
    out.setpoint = in.measured;
    out.motion_enabled = false;
    state.status = CycleStatus::kSafeState;
    const bool clearable = !IsBootFault(state.latched_fault) && in.measured_valid && in.command_valid &&
                           CommandPlausible(in.command) && JointsPlausible(p, in.measured) &&
                           measured.manipulator_um >= config.clearance_fault_um;
    if (clearable && in.command.acknowledge) {
      if (AtNeutral(in.command)) {
        state.latched_fault = FaultCode::kNone;
        state.have_setpoint = false;
        state.status = CycleStatus::kRunning;
      } else {
        state.status = CycleStatus::kAwaitingNeutral;
      }
    }
    t.fault = state.latched_fault;
    t.status = state.status;
    t.setpoint = out.setpoint;
    FillClearances(t, measured);
    t.voxel_reads = monitor.voxel_reads;
    t.clearance_passes = static_cast<std::uint8_t>(monitor_passes);
    out.status = state.status;
    return;
  }

  // The reference configuration: the last setpoint while the machine tracks
  // it, otherwise what was measured.
  JointAngles reference = in.measured;
  bool from_setpoint = false;
  if (state.have_setpoint) {
    bool tracking = true;
    for (std::uint32_t j = 0; j < kJointCount; ++j) {
      tracking = tracking && fx::AbsU32(SubWrap(state.last_setpoint.q[j], in.measured.q[j]).raw) <=
                                 static_cast<std::uint32_t>(config.tracking_window.raw);
    }
    if (tracking) {
      reference = state.last_setpoint;
      from_setpoint = true;
    }
  }
  // FK at the reference: the last cycle computed it when that is its setpoint.
  const ExcavatorPoses fk = from_setpoint ? state.last_setpoint_poses : ForwardKinematics(p, reference);

  // Operator command (cylindrical, at the teeth) -> Cartesian ΔX_I.
  const OperatorCommand& c = in.command;
  const auto d_r = static_cast<std::int32_t>(Increment(config.reach_speed_um_per_s, c.reach, config.period_us));
  const auto d_t = static_cast<std::int32_t>(Increment(config.swing_speed_um_per_s, c.swing, config.period_us));
  const auto d_z = static_cast<std::int32_t>(Increment(config.lift_speed_um_per_s, c.lift, config.period_us));
  const BinaryAngle curl = {static_cast<std::int32_t>(Increment(config.curl_rate_per_s.raw, c.curl, config.period_us))};
  const Vec3Um command = CylindricalToCartesian(fk.arm_heading, d_r, d_t, d_z);
  t.commanded_um = command;

  FilterResult f{};
  bool clipped = false;
  bool moved_setpoint = false;
  MotionContext motion{&p,   &config, &state,    reference, fk.teeth_um, fk.attitude, fk.arm_heading,
                       curl, command, reference, false,     fk};
  if (IsZero(command) && curl.raw == 0) {
    // At rest the setpoint stays exactly where it is: no IK round trip, no drift.
    WorkCounter work;
    if (from_setpoint) {
      f.current = state.last_setpoint_clearance;
    } else {
      state.clearance.Manipulator(fk.link, config.k_um, f.current, work);
      f.clearance_passes = 1;
    }
    f.accepted = f.current;
    f.outcome = FilterOutcome::kFree;
    f.lambda = LambdaMask{};
    f.voxel_reads = work.voxel_reads;
    out.setpoint = reference;
  } else {
    const PoseProvider provider(motion);
    const FilterSettings settings{config.k_um, kLinkBucket, config.slide};  // every pass with threshold k
    f = from_setpoint ? FilterCommand(state.clearance, fk.link, state.last_setpoint_clearance, command, settings,
                                      provider, state.workspace)
                      : FilterCommand(state.clearance, fk.link, command, settings, provider, state.workspace);
    const bool moved = Moves(f.outcome);
    moved_setpoint = moved;
    out.setpoint = moved ? motion.last_q : reference;
    clipped = moved && motion.last_clipped;
  }
  state.status = clipped ? CycleStatus::kJointLimited : CycleStatus::kRunning;
  state.last_setpoint = out.setpoint;
  state.last_setpoint_clearance = f.accepted;  // computed at exactly FK(out.setpoint)
  state.last_setpoint_poses = moved_setpoint ? motion.last_poses : fk;
  state.have_setpoint = true;
  out.motion_enabled = true;
  out.status = state.status;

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

}  // namespace core
