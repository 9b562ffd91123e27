#include "core/kinematics/excavator_kinematics.hpp"

#include "core/fixed/fixed_math.hpp"
#include "core/kinematics/joint_range.hpp"

namespace core {
namespace {

PoseUm Translation(std::int32_t x, std::int32_t y, std::int32_t z) { return {kIdentityQ30, {x, y, z}}; }

PoseUm Yaw(BinaryAngle a) { return {RotationZ(SinCos(a)), {0, 0, 0}}; }

PoseUm Pitch(BinaryAngle a) { return {RotationPitchUp(SinCos(a)), {0, 0, 0}}; }

std::int32_t MulQ30(std::int32_t a_um, std::int32_t q30) { return fx::MulShiftRound(a_um, q30, kQ30Bits); }

}  // namespace

ExcavatorPoses ForwardKinematics(const ExcavatorParams& p, const JointAngles& q) {
  ExcavatorPoses out{};
  const PoseUm base =
      Compose(Translation(p.base_position_um.x, p.base_position_um.y, p.base_position_um.z), Yaw(p.base_heading));
  const PoseUm house = Compose(Compose(base, Translation(0, 0, p.swing_height_um)), Yaw(q.q[kSwing]));
  const PoseUm boom = Compose(Compose(house, Translation(p.boom_foot_x_um, 0, p.boom_foot_z_um)), Pitch(q.q[kBoom]));
  const PoseUm stick = Compose(Compose(boom, Translation(p.boom_length_um, 0, 0)), Pitch(q.q[kStick]));
  const PoseUm bucket = Compose(Compose(stick, Translation(p.stick_length_um, 0, 0)), Pitch(q.q[kBucket]));
  out.link[kLinkTracks] = base;
  out.link[kLinkHouse] = house;
  out.link[kLinkBoom] = boom;
  out.link[kLinkStick] = stick;
  out.link[kLinkBucket] = bucket;
  out.teeth_um = Apply(bucket, {p.bucket_length_um, 0, 0});
  out.attitude = AddWrap(AddWrap(q.q[kBoom], q.q[kStick]), q.q[kBucket]);
  out.arm_heading = AddWrap(p.base_heading, q.q[kSwing]);
  return out;
}

CylindricalUm ToCylindrical(const ExcavatorParams& p, const Vec3Um& w) {
  const std::int32_t dx = fx::SubSat(w.x, p.base_position_um.x);
  const std::int32_t dy = fx::SubSat(w.y, p.base_position_um.y);
  const PolarResult polar = ToPolar(dx, dy);
  return {static_cast<std::int32_t>(polar.magnitude), polar.angle, fx::SubSat(w.z, p.base_position_um.z)};
}

Vec3Um CylindricalToCartesian(BinaryAngle heading, std::int32_t d_radius_um, std::int32_t d_tangential_um,
                              std::int32_t d_height_um) {
  const SinCosQ30 sc = SinCos(heading);
  // Radial unit (c, s), tangential unit (-s, c): swing left is counter-clockwise.
  return {fx::SubSat(MulQ30(d_radius_um, sc.cos_q30), MulQ30(d_tangential_um, sc.sin_q30)),
          fx::AddSat(MulQ30(d_radius_um, sc.sin_q30), MulQ30(d_tangential_um, sc.cos_q30)), d_height_um};
}

namespace {

// The teeth in the arm plane: the swing that faces them, and their signed
// radius and height from the swing axis at the boom's base.
struct ArmPlanePoint {
  BinaryAngle swing;
  std::int64_t radius_um;
  std::int64_t height_um;
};

bool ToArmPlane(const ExcavatorParams& p, const Vec3Um& teeth_um, BinaryAngle hint_swing, ArmPlanePoint& out) {
  // Into the base frame's horizontal polar coordinates.
  const std::int64_t dx = std::int64_t{teeth_um.x} - p.base_position_um.x;
  const std::int64_t dy = std::int64_t{teeth_um.y} - p.base_position_um.y;
  if (fx::Abs64(dx) > fx::kInt32Max || fx::Abs64(dy) > fx::kInt32Max) return false;
  const PolarResult polar = ToPolar(static_cast<std::int32_t>(dx), static_cast<std::int32_t>(dy));
  out.swing = hint_swing;
  if (polar.magnitude > 0) out.swing = SubWrap(polar.angle, p.base_heading);
  // The radius is signed along the arm plane: a tool point behind the swing
  // axis (possible when the arm is tucked in) keeps the hint's swing.
  out.radius_um = polar.magnitude;
  if (polar.magnitude > 0) {
    const BinaryAngle off = SubWrap(out.swing, hint_swing);
    if (off.raw > kAngle90.raw || off.raw < kAngleMinus90.raw) {
      out.swing = hint_swing;
      out.radius_um = -out.radius_um;
    }
  }
  out.height_um = std::int64_t{teeth_um.z} - p.base_position_um.z - p.swing_height_um;
  return true;
}

// Boom and stick angles that put the bucket pin at (u, w) from the boom foot
// pin, elbow down; false when the pin is out of the arm's reach.
bool BoomAndStickAngles(const ExcavatorParams& p, std::int64_t u, std::int64_t w, BinaryAngle& theta1,
                        BinaryAngle& theta2) {
  if (fx::Abs64(u) > fx::kInt32Max / 2 || fx::Abs64(w) > fx::kInt32Max / 2) return false;
  const std::int64_t l1 = p.boom_length_um;
  const std::int64_t l2 = p.stick_length_um;
  const std::int64_t d2 = u * u + w * w;  // µm², < 2^62
  const std::int64_t reach_max = l1 + l2;
  const std::int64_t reach_min = fx::Abs64(l1 - l2);
  if (d2 > reach_max * reach_max || d2 < reach_min * reach_min || d2 == 0) return false;
  // Law of cosines for the stick: cos θ2 = (d² - l1² - l2²) / (2 l1 l2), in
  // Q30. Both terms are scaled down by 2^16 first so the Q30 shift fits.
  const std::int64_t num = (d2 - l1 * l1 - l2 * l2) >> 16;
  const std::int64_t den = (2 * l1 * l2) >> 16;
  std::int64_t cos2 = fx::DivRound(num * kQ30One, den);
  if (cos2 > kQ30One) cos2 = kQ30One;
  if (cos2 < -kQ30One) cos2 = -kQ30One;
  const std::uint64_t one2 = std::uint64_t{1} << 60;
  const auto sin2_mag = static_cast<std::int32_t>(fx::Isqrt64(one2 - static_cast<std::uint64_t>(cos2 * cos2)));
  // Elbow down: the stick folds under the boom, θ2 = -acos(cos2).
  theta2 = {-PolarAngle(static_cast<std::int32_t>(cos2), sin2_mag).raw};
  const SinCosQ30 t2 = SinCos(theta2);
  // θ1 = atan2(w, u) - atan2(l2 sin θ2, l1 + l2 cos θ2).
  const BinaryAngle to_pin = PolarAngle(static_cast<std::int32_t>(u), static_cast<std::int32_t>(w));
  const std::int32_t k1 = static_cast<std::int32_t>(l1 + MulQ30(static_cast<std::int32_t>(l2), t2.cos_q30));
  const std::int32_t k2 = MulQ30(static_cast<std::int32_t>(l2), t2.sin_q30);
  theta1 = SubWrap(to_pin, PolarAngle(k1, k2));
  return true;
}

}  // namespace

IkResult InverseKinematics(const ExcavatorParams& p, const Vec3Um& teeth_um, BinaryAngle attitude,
                           const JointAngles& hint) {
  IkResult r{hint, IkStatus::kOk};
  ArmPlanePoint teeth{};
  if (!ToArmPlane(p, teeth_um, hint.q[kSwing], teeth)) {
    r.status = IkStatus::kUnreachable;
    return r;
  }
  // Bucket pin = teeth - L3 (cos φ, sin φ) in the arm plane, relative to the
  // boom foot pin.
  const SinCosQ30 phi = SinCos(attitude);
  const std::int64_t u = teeth.radius_um - MulQ30(p.bucket_length_um, phi.cos_q30) - p.boom_foot_x_um;
  const std::int64_t w = teeth.height_um - MulQ30(p.bucket_length_um, phi.sin_q30) - p.boom_foot_z_um;
  BinaryAngle theta1{};
  BinaryAngle theta2{};
  if (!BoomAndStickAngles(p, u, w, theta1, theta2)) {
    r.status = IkStatus::kUnreachable;
    return r;
  }
  const BinaryAngle theta3 = SubWrap(SubWrap(attitude, theta1), theta2);

  bool clipped = false;
  // From the hint, the short way, stopping at a limit (joint_range.hpp): an
  // angle past a limit goes to that limit, also where a range reaches the
  // wrap at ±180°.
  r.q.q[kSwing] = StepWithinRange(RangeOf(p, kSwing), hint.q[kSwing], teeth.swing, clipped);
  r.q.q[kBoom] = StepWithinRange(RangeOf(p, kBoom), hint.q[kBoom], theta1, clipped);
  r.q.q[kStick] = StepWithinRange(RangeOf(p, kStick), hint.q[kStick], theta2, clipped);
  r.q.q[kBucket] = StepWithinRange(RangeOf(p, kBucket), hint.q[kBucket], theta3, clipped);
  if (clipped) r.status = IkStatus::kClipped;
  return r;
}

}  // namespace core
