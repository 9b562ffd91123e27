// Kinematic parameters of the excavator chain (method §6): swing about a
// vertical axis, then boom, stick and bucket about three parallel horizontal
// axes. They travel in the table image's kinematics section, so the
// controller and the sphere model always describe the same machine.
//
// Frames (right-handed, z up): the base frame sits on the ground at the
// swing axis. The house frame turns by the swing angle about z and sits
// swing_height above the base. The boom frame is at the boom foot pin, offset
// (boom_foot_x, 0, boom_foot_z) in the house frame, its x along the pin-to-pin
// line, pitched up by the boom angle. The stick frame is at the boom tip pin,
// pitched by the stick angle relative to the boom; the bucket frame at the
// stick tip pin, pitched by the bucket angle relative to the stick; its x
// points from the bucket pin to the teeth.
#pragma once

#include <cstdint>

#include "core/fixed/angle.hpp"
#include "core/fixed/length.hpp"

namespace core {

inline constexpr std::uint32_t kJointCount = 4;
enum Joint : std::uint32_t { kSwing = 0, kBoom = 1, kStick = 2, kBucket = 3 };

// Link order in the image and the model; links with no joint of their own
// (tracks, house) ride on the frame named here.
enum LinkId : std::uint32_t {
  kLinkTracks = 0,
  kLinkHouse = 1,
  kLinkBoom = 2,
  kLinkStick = 3,
  kLinkBucket = 4,
  kExcavatorLinkCount = 5,
};

struct ExcavatorParams {
  Vec3Um base_position_um;   // world position of the base frame
  BinaryAngle base_heading;  // world yaw of the base frame
  std::int32_t swing_height_um;
  std::int32_t boom_foot_x_um;
  std::int32_t boom_foot_z_um;
  std::int32_t boom_length_um;    // boom foot pin to boom tip pin
  std::int32_t stick_length_um;   // boom tip pin to bucket pin
  std::int32_t bucket_length_um;  // bucket pin to teeth
  BinaryAngle joint_min[kJointCount];
  BinaryAngle joint_max[kJointCount];
  BinaryAngle joint_rate_max_per_s[kJointCount];
};

}  // namespace core
