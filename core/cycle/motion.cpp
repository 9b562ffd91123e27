#include "core/cycle/motion.hpp"

#include "core/fixed/fixed_math.hpp"
#include "core/kinematics/joint_range.hpp"

namespace core::cycle {
namespace {

constexpr std::int64_t kUsPerS = 1000000;
constexpr std::int32_t kSlideBackOffUm = 4;

// Per-cycle increment of a rate, for a deflection in per-mille.
std::int64_t Increment(std::int64_t rate_per_s, std::int16_t deflection, std::uint32_t period_us) {
  return fx::DivRound(rate_per_s * deflection * static_cast<std::int64_t>(period_us), kUsPerS * kStickFull);
}

std::int32_t MulQ30(std::int32_t a_um, std::int32_t q30) { return fx::MulShiftRound(a_um, q30, kQ30Bits); }

enum class StepFit : std::uint8_t { kFits, kShortened, kRefused };

// No tunnelling: the joint step from `reference` to q may carry no sphere
// further than limit_um. A longer step is scaled by room / bound, keeping its
// direction in joint space. The bound is a sum over joints of |Δθ_j| times a
// reach, rounded up twice a joint, so scaling (towards zero) lets it grow
// back by at most 2 µm a joint: room keeps that margin, and the re-check
// passes by construction (it stays, as the proof's witness).
StepFit FitStepBound(const ExcavatorParams& p, const ControllerState& state, std::int32_t limit_um,
                     const JointAngles& reference, JointAngles& q) {
  const std::int64_t bound = SphereStepBoundUm(state, reference, q);
  if (bound <= limit_um) return StepFit::kFits;
  const std::int64_t room = std::int64_t{limit_um} - 2 * std::int64_t{kJointCount};
  if (room <= 0) return StepFit::kRefused;
  for (std::uint32_t j = 0; j < kJointCount; ++j) {
    // |delta| <= the joint's rate step < 2^31 (the caller's rate limit), room < 2^31.
    const std::int64_t delta = JointStep(RangeOf(p, j), reference.q[j], q.q[j]);
    q.q[j] = AddWrap(reference.q[j], {static_cast<std::int32_t>(delta * room / bound)});
  }
  return SphereStepBoundUm(state, reference, q) <= limit_um ? StepFit::kShortened : StepFit::kRefused;
}

}  // namespace

CartesianCommand CommandToCartesian(const ControllerConfig& config, const OperatorCommand& c, BinaryAngle arm_heading) {
  const auto d_r = static_cast<std::int32_t>(Increment(config.reach_speed_um_per_s, c.reach, config.period_us));
  const auto d_t = static_cast<std::int32_t>(Increment(config.swing_speed_um_per_s, c.swing, config.period_us));
  const auto d_z = static_cast<std::int32_t>(Increment(config.lift_speed_um_per_s, c.lift, config.period_us));
  const BinaryAngle curl = {static_cast<std::int32_t>(Increment(config.curl_rate_per_s.raw, c.curl, config.period_us))};
  return {CylindricalToCartesian(arm_heading, d_r, d_t, d_z), curl};
}

Reference ChooseReference(const ControllerConfig& config, const ControllerState& state, const JointAngles& measured) {
  if (state.have_setpoint) {
    bool tracking = true;
    for (std::uint32_t j = 0; j < kJointCount; ++j) {
      tracking = tracking && fx::AbsU32(SubWrap(state.last_setpoint.q[j], measured.q[j]).raw) <=
                                 static_cast<std::uint32_t>(config.tracking_window.raw);
    }
    if (tracking) return {state.last_setpoint, true};
  }
  return {measured, false};
}

MotionContext StartMotion(const ExcavatorParams& p, const ControllerConfig& config, const ControllerState& state,
                          const JointAngles& reference, const ExcavatorPoses& fk, const CartesianCommand& command) {
  return MotionContext{
      .params = &p,
      .config = &config,
      .state = &state,
      .reference = reference,
      .teeth_um = fk.teeth_um,
      .attitude = fk.attitude,
      .heading = fk.arm_heading,
      .curl_step = command.curl_step,
      .command = command.translation_um,
      .last_q = reference,
      .last_clipped = false,
      .last_poses = fk,
  };
}

// In a slide, a component the filter removed becomes a back-off of
// kSlideBackOffUm away from the obstacle instead of an exact 0. Why: the
// IK/FK round trip moves spheres by a few µm, and a sphere resting exactly
// on a voxel face would drop into the next voxel, whose code is ρ/δ steps
// lower, and fail the re-check: the bucket would freeze on the stencil.
// The back-off is imperceptible, points away from the obstacle, and the
// filter's re-check still judges the configuration it produces.
Vec3Um MotionContext::SlideBackOff(const Vec3Um& kept) const {
  auto axis = [](std::int32_t kept_c, std::int32_t commanded_c) {
    if (kept_c != 0 || commanded_c == 0) return std::int32_t{0};
    return commanded_c > 0 ? -kSlideBackOffUm : kSlideBackOffUm;
  };
  return {axis(kept.x, command.x), axis(kept.y, command.y), axis(kept.z, command.z)};
}

// Turning the bucket about its teeth by Δφ moves each of its spheres by at
// most |Δφ| times its distance from the teeth, which is at most the bucket's
// reach from its pin plus L3. In contact that can press the bucket's back
// into the surface it slides on (a fill curl at the end of a floor pass
// rolls the bucket onto its back), so the curled candidate lifts the teeth
// by that much away from the surface: against each commanded component the
// slide removed, or straight up for a curl alone. Bounded: reach < 2^28 µm
// (InitController) and |Δφ| <= 2^31, as in SphereStepBoundUm.
Vec3Um MotionContext::CurlLift(const Vec3Um& kept) const {
  const std::uint64_t turn = fx::AbsU32(curl_step.raw);
  const std::uint64_t reach = static_cast<std::uint64_t>(state->joint_reach_um[kBucket]) +
                              static_cast<std::uint64_t>(fx::Max(0, params->bucket_length_um));
  const std::uint64_t arc = ((turn * reach + 0xFFFF) >> 16) * 6434;  // 2π rounded up to 6434 / 1024
  const std::uint64_t lift_um = (arc + (std::uint64_t{1} << 26) - 1) >> 26;
  const std::int32_t lift = lift_um < 1000000 ? static_cast<std::int32_t>(lift_um) : 1000000;  // 1 m: a far bound
  auto axis = [lift](std::int32_t kept_c, std::int32_t commanded_c) {
    if (kept_c != 0 || commanded_c == 0) return std::int32_t{0};
    return commanded_c > 0 ? -lift : lift;
  };
  const Vec3Um away{axis(kept.x, command.x), axis(kept.y, command.y), axis(kept.z, command.z)};
  return IsZero(away) ? Vec3Um{0, 0, lift} : away;
}

bool MotionContext::operator()(const Vec3Um& translation_um, Attitude mode, PoseUm* out) {
  BinaryAngle att = attitude;
  Vec3Um target = Add(teeth_um, translation_um);
  // A slide's candidates, curled or not: the removed components back off.
  if (mode != Attitude::kCommanded) target = Add(target, SlideBackOff(translation_um));
  // Curled at the teeth: the IK holds the teeth on the slid target while
  // the bucket turns, so the arm takes up the curl's swing of the teeth.
  if (mode == Attitude::kCurledAtTeeth) {
    att = AddWrap(attitude, curl_step);
    target = Add(target, CurlLift(translation_um));
  }
  if (mode == Attitude::kCommanded && curl_step.raw != 0) {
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
    delta[j] = JointStep(RangeOf(*params, j), reference.q[j], q.q[j]);  // along the range: |delta| < 2^32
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
  // No tunnelling: no step may carry a sphere further than the configured
  // bound (<= k) in one cycle. A longer step (a long period, full stick) is
  // shortened to fit, keeping its direction, rather than refused: refusing
  // would freeze the machine at every full deflection.
  const StepFit fit = FitStepBound(*params, *state, config->max_sphere_step_um, reference, q);
  if (fit == StepFit::kRefused) return false;
  clipped = clipped || fit == StepFit::kShortened;
  last_poses = ForwardKinematics(*params, q);
  for (std::uint32_t l = 0; l < kExcavatorLinkCount; ++l) out[l] = last_poses.link[l];
  last_q = q;
  last_clipped = clipped;
  return true;
}

}  // namespace core::cycle
