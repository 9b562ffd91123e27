// The motion arithmetic of one cycle (method §4): the operator's joystick as
// a Cartesian step of the teeth, the reference configuration the step starts
// from, and the pose provider the filter asks for candidate configurations
// (IK, joint rate limits, the no-tunnelling bound, FK). The step's own parts,
// used by core/cycle/controller.cpp only.
#pragma once

#include <cstdint>

#include "core/cycle/controller.hpp"
#include "core/kinematics/excavator_kinematics.hpp"

namespace core::cycle {

// The operator's command as this cycle's step of the teeth.
struct CartesianCommand {
  Vec3Um translation_um;  // ΔX_I
  BinaryAngle curl_step;
};

constexpr bool AtRest(const CartesianCommand& c) { return IsZero(c.translation_um) && c.curl_step.raw == 0; }

// Operator command (cylindrical, at the teeth) -> Cartesian ΔX_I, for the arm
// plane at `arm_heading`, and the curl step: each axis's full-stick speed
// times its deflection times the period.
CartesianCommand CommandToCartesian(const ControllerConfig& config, const OperatorCommand& c, BinaryAngle arm_heading);

// The configuration the step starts from: the last setpoint while the
// machine tracks it (every joint within the tracking window), otherwise what
// was measured.
struct Reference {
  JointAngles q;
  bool from_setpoint;
};
Reference ChooseReference(const ControllerConfig& config, const ControllerState& state, const JointAngles& measured);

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

  // In a slide, a component the filter removed becomes a back-off away from
  // the obstacle instead of an exact 0 (motion.cpp says why).
  Vec3Um SlideBackOff(const Vec3Um& kept) const;
  // Curled at the teeth in contact, the teeth also move off the surface by
  // the most the curl can carry any bucket sphere towards it (motion.cpp).
  Vec3Um CurlLift(const Vec3Um& kept) const;

  // The filter's pose provider (core/filter/filter.hpp): the link poses for
  // the teeth moved by `translation_um`, with the curl step as `mode` says;
  // false when IK cannot reach it or the step could tunnel.
  bool operator()(const Vec3Um& translation_um, Attitude mode, PoseUm* out);
};

// The motion context at the reference, whose poses are `fk`, for `command`.
// Until the filter asks for a candidate, its last result is the reference.
MotionContext StartMotion(const ExcavatorParams& p, const ControllerConfig& config, const ControllerState& state,
                          const JointAngles& reference, const ExcavatorPoses& fk, const CartesianCommand& command);

}  // namespace core::cycle
