// Forward and closed-form inverse kinematics of the excavator chain
// (method §4, §6), in fixed point. Frames: see excavator_params.hpp.
//
// The tool point is the bucket's teeth. Its attitude φ is the bucket's pitch
// in the arm plane, φ = boom + stick + bucket (three parallel axes), so
// holding φ holds the bucket's attitude in the world while the bucket
// translates (method §4: in slippery contact only translations pass).
//
// Error bound (host_tests/core/kinematics): FK positions within 4 µm + 1e-8
// relative of a double reference; IK(FK(q)) returns q within 2^-20 turn
// (3.4e-4°) over the whole joint range away from the stretched-out
// singularity (|cos(stick)| < 0.999).
#pragma once

#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/fixed/rotation.hpp"
#include "core/kinematics/excavator_params.hpp"

namespace core {

struct ExcavatorPoses {
  PoseUm link[kExcavatorLinkCount];  // world poses of tracks, house, boom, stick, bucket
  Vec3Um teeth_um;                   // world position of the tool point
  BinaryAngle attitude;              // φ: bucket pitch in the arm plane
  BinaryAngle arm_heading;           // world yaw of the arm plane (base heading + swing)
};

ExcavatorPoses ForwardKinematics(const ExcavatorParams& p, const JointAngles& q);

// The tool point in cylindrical coordinates about the swing axis, relative
// to the base frame: radius, world heading, height above the base.
struct CylindricalUm {
  std::int32_t radius_um;
  BinaryAngle heading;
  std::int32_t height_um;
};

CylindricalUm ToCylindrical(const ExcavatorParams& p, const Vec3Um& world_um);

// Operator increments in cylindrical coordinates at the tool point (µm;
// swing as a tangential displacement) -> a world Cartesian translation.
Vec3Um CylindricalToCartesian(BinaryAngle heading, std::int32_t d_radius_um, std::int32_t d_tangential_um,
                              std::int32_t d_height_um);

enum class IkStatus : std::uint8_t {
  kOk = 0,
  kClipped,      // a joint limit was hit; the returned joints are clamped
  kUnreachable,  // the point is outside the arm's annulus
};

struct IkResult {
  JointAngles q;
  IkStatus status;
};

// Joints that put the teeth at `teeth_um` with attitude φ. The elbow
// solution is the excavator's (stick folded under the boom: stick angle
// <= 0). Swing keeps `hint`'s value when the point is on the swing axis.
// Each joint moves from `hint` the short way and stops at the limit it
// meets (joint_range.hpp, StepWithinRange): kClipped then.
IkResult InverseKinematics(const ExcavatorParams& p, const Vec3Um& teeth_um, BinaryAngle attitude,
                           const JointAngles& hint);

}  // namespace core
