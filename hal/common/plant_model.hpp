// A deterministic, integer model of the excavator's joints, shared by the
// host simulation (hal/host) and the board backends (hal/mps2), so that the
// same scenario gives bit-identical telemetry on both: per joint, a rate
// limit, a first-order hydraulic lag, encoder quantisation and optional
// sensor noise from a seeded integer PRNG. It can inject one sensor or joint
// fault from a given cycle on, for the controller's plausibility checks.
#pragma once

#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/kinematics/excavator_params.hpp"

namespace hal {

// What goes wrong, on one joint, from one cycle on.
enum class PlantFaultKind : std::uint8_t {
  kNone = 0,
  kEncoderJump = 1,   // the reading jumps by `magnitude` counts and keeps the offset
  kEncoderStuck = 2,  // the reading freezes at its value of the cycle before
  kEncoderDrift = 3,  // the reading's offset grows by `magnitude` counts per cycle
  kJointSeized = 4,   // the joint stops moving; its encoder still reads it (with noise)
};
inline constexpr std::uint8_t kPlantFaultKindMax = 4;

struct PlantFault {
  PlantFaultKind kind;
  std::uint8_t joint;        // core::Joint, < kJointCount
  std::uint32_t from_cycle;  // the first cycle whose reading (or motion into it) is faulty
  std::int32_t magnitude;    // binary-angle counts: the jump, or the drift per cycle
};

struct PlantConfig {
  std::uint32_t lag_time_constant_us;  // first-order lag of the valve + cylinder
  std::int32_t encoder_lsb;            // binary-angle counts per encoder step (power of two)
  std::int32_t noise_amplitude;        // ± uniform sensor noise, binary-angle counts (0: off)
  std::uint32_t noise_seed;
  PlantFault fault;  // kNone: a healthy plant
};

class PlantModel {
 public:
  void Init(const core::ExcavatorParams& params, const PlantConfig& config, const core::JointAngles& initial);
  // Advance by one period towards the setpoints (or hold if !moving), into
  // cycle `next_cycle`.
  void Step(const core::JointAngles& setpoint, bool moving, std::uint32_t period_us, std::uint32_t next_cycle);
  // What the encoders report in `cycle`: quantised, with noise and any
  // injected encoder fault. Called once per cycle, in order.
  core::JointAngles Measure(std::uint32_t cycle);
  // The true joint angles (for the simulator's soil model and pictures).
  const core::JointAngles& actual() const { return actual_; }

 private:
  bool FaultActive(PlantFaultKind kind, std::uint32_t cycle) const {
    return config_.fault.kind == kind && config_.fault.joint < core::kJointCount && cycle >= config_.fault.from_cycle;
  }

  core::ExcavatorParams params_{};
  PlantConfig config_{};
  core::JointAngles actual_{};
  core::JointAngles last_reading_{};
  std::int64_t encoder_offset_ = 0;  // the jump or the accumulated drift, counts
  std::uint32_t rng_ = 1;
};

}  // namespace hal
