#include "core/cycle/controller.hpp"

#include "core/clearance/evaluator.hpp"
#include "core/cycle/motion.hpp"
#include "core/cycle/safe_state.hpp"
#include "core/cycle/step_telemetry.hpp"
#include "core/fixed/fixed_math.hpp"
#include "core/kinematics/excavator_kinematics.hpp"

namespace core {
namespace {

std::int32_t MaxSphereNormUm(const LinkModel& link) {
  std::int32_t m = 0;
  for (std::uint32_t s = 0; s < link.sphere_count; ++s) {
    m = fx::Max(m, static_cast<std::int32_t>(NormCeilUm(link.spheres[s].centre_um)));
  }
  return m;
}

}  // namespace

std::uint32_t MaxVoxelReadsPerCycle(const ManipulatorModel& model, SlideRule slide, bool approach_band,
                                    bool curl_in_contact) {
  const std::uint32_t bucket = model.link_count > kLinkBucket ? model.links[kLinkBucket].sphere_count : 0;
  // Culled passes (monitor, current, candidate, re-checks) may each read one
  // voxel per cluster on top of their spheres.
  const std::uint32_t culled_passes = 3 + MaxRechecksPerFilter(slide, curl_in_contact);
  // With an approach band, its pass over the bucket (one more culled pass).
  const std::uint32_t band = approach_band ? MaxVoxelReadsPerApproachBand(bucket) + ClusterCount(model) : 0;
  return MaxVoxelReadsPerFilter(model.TotalSpheres(), bucket, slide, curl_in_contact) + model.TotalSpheres() +
         culled_passes * ClusterCount(model) + band;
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
  if (ValidateConfigForTables(config, tables) != ConfigFault::kNone) {
    state.latched_fault = FaultCode::kConfigInvalid;
    state.status = CycleStatus::kSafeState;
    return Status::kInvalidArgument;
  }
  ManipulatorModel model = tables.model;
  if (!config.use_image_modes) {
    for (std::uint32_t l = 0; l < kExcavatorLinkCount; ++l) model.links[l].mode = config.link_mode[l];
  }
  state.clearance.Bind(tables.map, model, ClearancePath::kCulledMemo);
  state.clearance.ClearUtilities();
  for (std::uint32_t i = 0; i < tables.info.utility_count; ++i) {  // <= kMaxUtilityCapsules: the parser's limit
    if (!state.clearance.AddUtility(UtilityCapsuleAt(tables, i))) {
      state.clearance.ClearUtilities();
      state.latched_fault = FaultCode::kTablesInvalid;
      state.status = CycleStatus::kSafeState;
      return Status::kFailedPrecondition;
    }
  }
  state.work_budget = CycleWorkBudget(config, model);
  state.clearance.SetSelfPairs(config.self_collision_pairs);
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

void LatchFault(ControllerState& state, FaultCode code) {
  if (state.latched_fault == FaultCode::kNone) state.latched_fault = code;
  state.status = CycleStatus::kSafeState;
  state.have_setpoint = false;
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
  const ClearanceReport& last = state.last_setpoint_clearance;
  // A self pair's two spheres each move at most moved_um: their distance at
  // most twice that.
  return std::int64_t{last.manipulator_um} - moved_um >= config.clearance_fault_um &&
         std::int64_t{last.self_um} - 2 * moved_um >= config.clearance_fault_um;
}

// The clearance at the measured joints, which latches kClearanceLost below
// the fault threshold. `measured` is left untouched when no pass runs: when
// the last setpoint proves it, or after a boot fault. Returns the passes run.
std::uint32_t MonitorMeasuredClearance(const TablesView& tables, const ControllerConfig& config, const CycleInput& in,
                                       ControllerState& state, ClearanceReport& measured, WorkCounter& monitor) {
  if (state.latched_fault == FaultCode::kNone && MonitorProvenByLastSetpoint(state, config, in.measured)) {
    // Nothing to read: the measured configuration is proven clear of the
    // fault threshold, and `measured` is not used on this path.
    return 0;
  }
  if (cycle::IsBootFault(state.latched_fault)) return 0;
  const ExcavatorPoses now = ForwardKinematics(tables.kinematics, in.measured);
  ++monitor.poses;
  // Culled: exact below the fault threshold and k + w (telemetry, zones), lower bounds above.
  state.clearance.Manipulator(now.link, fx::Max(ZoneThresholdUm(config), config.clearance_fault_um), measured, monitor);
  const std::int32_t worst = fx::Min(measured.manipulator_um, measured.self_um);  // self-contact too
  if (state.latched_fault == FaultCode::kNone && worst < config.clearance_fault_um) {
    LatchFault(state, FaultCode::kClearanceLost);
  }
  return 1;
}

// At rest the setpoint stays exactly where it is: no IK round trip, no
// drift. Its clearance is the last cycle's when the reference is its
// setpoint, else one pass at the reference's poses `fk`.
void HoldAtRest(const ControllerConfig& config, bool from_setpoint, const ExcavatorPoses& fk, ControllerState& state,
                FilterResult& f) {
  WorkCounter work;
  if (from_setpoint) {
    f.current = state.last_setpoint_clearance;
  } else {
    state.clearance.Manipulator(fk.link, ZoneThresholdUm(config), f.current, work);
    f.clearance_passes = 1;
  }
  f.accepted = f.current;
  f.outcome = FilterOutcome::kFree;
  f.lambda = LambdaMask{};
  f.voxel_reads = work.voxel_reads;
}

// Fractional λ on the command before the filter (core/filter/approach_band.hpp).
// Skipped with no band, and when the last cycle already found the bucket
// below k at this very reference: the slippery rule acts alone there.
std::uint16_t SlowInApproachBand(const ControllerConfig& config, bool from_setpoint, const ExcavatorPoses& fk,
                                 ControllerState& state, cycle::MotionContext& motion, WorkCounter& work) {
  if (config.approach_band_um <= 0) return kApproachScaleFull;
  if (from_setpoint && state.last_setpoint_clearance.link_um[kLinkBucket] < config.k_um) return kApproachScaleFull;
  const FilterSettings settings{config.k_um, kLinkBucket, config.slide};
  const ApproachResult band = SlowTowardsObstacles(state.clearance, fk.link, motion.command, settings,
                                                   config.approach_band_um, state.workspace, work);
  motion.command = band.command_um;
  return band.scale;
}

// The sticky and slippery filter on the command from the reference's poses
// `fk`, asking `motion` for candidate configurations, within `work_limit`
// reads; it continues state.filter_progress.
FilterResult FilterMotion(const ControllerConfig& config, bool from_setpoint, const ExcavatorPoses& fk,
                          ControllerState& state, cycle::MotionContext& motion, std::uint64_t work_limit) {
  const PoseProvider provider(motion);
  // Decisions at k; every pass exact below k + w, as the monitor's and the rest's.
  const bool curls = config.curl_in_contact && motion.curl_step.raw != 0;
  const FilterSettings settings{config.k_um, kLinkBucket, config.slide, ZoneThresholdUm(config), work_limit, curls};
  const ClearanceReport* known = from_setpoint ? &state.last_setpoint_clearance : nullptr;
  return FilterCommand(state.clearance, fk.link, known, motion.command, settings, provider, state.workspace,
                       state.filter_progress);
}

// A decision the last cycle deferred continues only from the setpoint it
// held, which the reference then is.
bool ContinuesPending(const ControllerState& state, const cycle::Reference& reference) {
  return state.pending.active && reference.from_setpoint && reference.q == state.pending.at_setpoint;
}

void DropPending(ControllerState& state) {
  state.pending = PendingDecision{};
  state.filter_progress = FilterProgress{};
}

// The band and the filter on a moving command, within the cycle's read
// budget (core/cycle/work_budget.hpp). `cycle_work` holds the monitor's
// reads so far, and takes the band's. A continued decision uses the
// latched command, and the band's result when the band had finished.
FilterResult FilterWithinBudget(const ControllerConfig& config, const cycle::Reference& reference,
                                const ExcavatorPoses& fk, ControllerState& state, cycle::MotionContext& motion,
                                WorkCounter& cycle_work, std::uint16_t& approach_scale) {
  const bool continues = ContinuesPending(state, reference);
  cycle_work.work_limit = state.work_budget;
  if (continues && state.pending.band_done) {
    motion.command = state.pending.banded_um;
    approach_scale = state.pending.approach_scale;
  } else {
    approach_scale = SlowInApproachBand(config, reference.from_setpoint, fk, state, motion, cycle_work);
  }
  const bool band_done = !cycle_work.stopped;
  const std::uint64_t used = cycle_work.Units();
  // A band the budget stopped leaves the filter nothing: it only
  // completes f_r (when unknown) and defers.
  const std::uint64_t left = band_done && used < state.work_budget ? state.work_budget - used : 0;
  const FilterResult f = FilterMotion(config, reference.from_setpoint, fk, state, motion, left);
  if (f.outcome != FilterOutcome::kDeferred) {
    DropPending(state);
  } else if (!continues || !state.pending.band_done) {
    state.pending.active = true;
    state.pending.at_setpoint = reference.q;
    state.pending.band_done = band_done;
    state.pending.banded_um = motion.command;
    state.pending.approach_scale = approach_scale;
  }
  return f;
}

// Drive to the filter's last candidate when the setpoint `moved`, else stay
// at the reference; remember the setpoint with its clearance and poses,
// which the next cycle reuses when it starts from there.
void CommitSetpoint(const FilterResult& f, bool moved, const cycle::MotionContext& motion, const ExcavatorPoses& fk,
                    ControllerState& state, CycleOutput& out) {
  out.setpoint = moved ? motion.last_q : motion.reference;
  const bool clipped = moved && motion.last_clipped;
  state.status = clipped ? CycleStatus::kJointLimited : CycleStatus::kRunning;
  state.last_setpoint = out.setpoint;
  state.last_setpoint_clearance = f.accepted;  // computed at exactly FK(out.setpoint)
  state.last_setpoint_poses = moved ? motion.last_poses : fk;
  state.have_setpoint = true;
  out.motion_enabled = true;
  out.status = state.status;
}

}  // namespace

void Step(const TablesView& tables, const ControllerConfig& config, ControllerState& state, const CycleInput& in,
          CycleOutput& out) {
  out = CycleOutput{};
  cycle::StartTelemetry(state.cycle++, in, out.telemetry);
  const ExcavatorParams& p = tables.kinematics;
  if (!cycle::IsBootFault(state.latched_fault)) cycle::LatchInputFaults(p, config, in, state);

  ClearanceReport measured{};
  measured.self_um = fx::kInt32Max;  // no self pair known until the monitor runs
  measured.self_pair = kNoSelfPair;
  measured.utility_um = fx::kInt32Max;  // nor utility
  measured.utility_capsule = kNoUtility;
  WorkCounter monitor;
  const std::uint32_t monitor_passes = MonitorMeasuredClearance(tables, config, in, state, measured, monitor);
  // Safe state: hold, until acknowledged with the joystick at neutral.
  if (state.latched_fault != FaultCode::kNone) {
    cycle::HoldInSafeState(p, config, in, measured, state, out);
    cycle::WriteHeldTelemetry(state, out, measured, monitor, monitor_passes, out.telemetry);
    cycle::WriteZones(config, state, out.telemetry);
    return;
  }

  const cycle::Reference reference = cycle::ChooseReference(config, state, in.measured);
  // FK at the reference: the last cycle computed it when that is its setpoint.
  const ExcavatorPoses fk = reference.from_setpoint ? state.last_setpoint_poses : ForwardKinematics(p, reference.q);
  if (!reference.from_setpoint) ++monitor.poses;  // charged to the cycle's work budget
  const cycle::CartesianCommand command = cycle::CommandToCartesian(config, in.command, fk.arm_heading);
  // A deferred decision continues on the command that started it.
  if (cycle::AtRest(command) || !ContinuesPending(state, reference)) DropPending(state);
  const cycle::CartesianCommand latched =
      state.pending.active ? cycle::CartesianCommand{state.pending.command_um, state.pending.curl_step} : command;
  cycle::MotionContext motion = cycle::StartMotion(p, config, state, reference.q, fk, latched);
  FilterResult f{};
  bool moved = false;
  std::uint16_t approach_scale = kApproachScaleFull;
  if (cycle::AtRest(command)) {
    HoldAtRest(config, reference.from_setpoint, fk, state, f);
  } else {
    f = FilterWithinBudget(config, reference, fk, state, motion, monitor, approach_scale);
    if (state.pending.active) {
      state.pending.command_um = latched.translation_um;
      state.pending.curl_step = latched.curl_step;
    }
    moved = Moves(f.outcome);
  }
  CommitSetpoint(f, moved, motion, fk, state, out);
  out.work_units = monitor.Units() + f.work_units;
  cycle::WriteFilteredTelemetry(command.translation_um, f, out, monitor, monitor_passes, out.telemetry);
  out.telemetry.approach_scale = approach_scale;
  cycle::WriteZones(config, state, out.telemetry);
}

}  // namespace core
