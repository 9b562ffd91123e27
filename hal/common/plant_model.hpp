// A deterministic, integer model of the excavator's joints, shared by the
// host simulation (hal/host) and the board backends (hal/mps2), so that the
// same scenario gives bit-identical telemetry on both: per joint, a rate
// limit, a first-order hydraulic lag, encoder quantisation and optional
// sensor noise from a seeded integer PRNG.
#pragma once

#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/kinematics/excavator_params.hpp"

namespace hal {

struct PlantConfig {
  std::uint32_t lag_time_constant_us;  // first-order lag of the valve + cylinder
  std::int32_t encoder_lsb;            // binary-angle counts per encoder step (power of two)
  std::int32_t noise_amplitude;        // ± uniform sensor noise, binary-angle counts (0: off)
  std::uint32_t noise_seed;
};

class PlantModel {
 public:
  void Init(const core::ExcavatorParams& params, const PlantConfig& config, const core::JointAngles& initial);
  // Advance by one period towards the setpoints (or hold if !moving).
  void Step(const core::JointAngles& setpoint, bool moving, std::uint32_t period_us);
  // What the encoders report now: quantised, with noise.
  core::JointAngles Measure();
  // The true joint angles (for the simulator's soil model and pictures).
  const core::JointAngles& actual() const { return actual_; }

 private:
  core::ExcavatorParams params_{};
  PlantConfig config_{};
  core::JointAngles actual_{};
  std::uint32_t rng_ = 1;
};

}  // namespace hal
