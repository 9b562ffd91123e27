// Angles along a joint's range (ExcavatorParams::joint_min .. joint_max).
//
// A binary angle wraps at ±180°, and a range may reach it: the reference
// bucket turns from -180° to 30°. Compared as plain signed numbers, an angle
// a hair past -180° reads as +179.9°, past the other limit, and a clamp or a
// step towards it would go the wrong way round, through the arc the joint
// cannot reach. Measured from the middle of the range instead, the wrap falls
// in the middle of that arc, so near the range and inside it the offsets are
// ordered as the joint moves. A joint whose range is the whole turn (the
// swing, -180° to 180°) rotates freely: its offsets wrap where its angles do.
#pragma once

#include <cstdint>

#include "core/fixed/angle.hpp"
#include "core/kinematics/excavator_params.hpp"

namespace core {

struct JointRange {
  BinaryAngle middle;
  std::int64_t lo_offset;  // joint_min - middle, <= 0
  std::int64_t hi_offset;  // joint_max - middle, >= 0
  bool whole_turn;         // no arc outside the range
};

// The image guarantees joint_min <= joint_max as signed angles
// (ImageFault::kJointLimitsInverted), so the width lies in [0, 2^32).
constexpr JointRange RangeOf(const ExcavatorParams& p, std::uint32_t j) {
  const std::int64_t lo = p.joint_min[j].raw;
  const std::int64_t width = std::int64_t{p.joint_max[j].raw} - lo;
  const std::int64_t middle = lo + width / 2;  // within [lo, hi]: an int32
  return {{static_cast<std::int32_t>(middle)}, lo - middle, lo + width - middle, width >= 0xFFFFFFFF};
}

// The angle's offset from the middle of the range, in [-2^31, 2^31).
constexpr std::int64_t OffsetInRange(const JointRange& r, BinaryAngle a) { return SubWrap(a, r.middle).raw; }

// Where the joint gets moving from `from` towards `to` the short way round
// (at most half a turn) and stopping at the limit it meets: `to` when that
// way stays in the range, else the limit, with `clipped` set. A target just
// past a limit stops at that limit, never at the other one, and a joint
// never turns the long way to reach a target across the arc it cannot pass.
constexpr BinaryAngle StepWithinRange(const JointRange& r, BinaryAngle from, BinaryAngle to, bool& clipped) {
  if (r.whole_turn) return to;
  const std::int64_t u = OffsetInRange(r, from) + SubWrap(to, from).raw;  // |u| <= 2^32
  if (u < r.lo_offset || u > r.hi_offset) {
    clipped = true;
    return AddWrap(r.middle, {static_cast<std::int32_t>(u < r.lo_offset ? r.lo_offset : r.hi_offset)});
  }
  return to;  // middle + u == to modulo a turn, and u lies in the range
}

// The joint's step from `from` to `to` along its range, |step| < 2^32: never
// through the arc outside the range. A whole turn steps the short way.
constexpr std::int64_t JointStep(const JointRange& r, BinaryAngle from, BinaryAngle to) {
  if (r.whole_turn) return SubWrap(to, from).raw;
  return OffsetInRange(r, to) - OffsetInRange(r, from);
}

}  // namespace core
