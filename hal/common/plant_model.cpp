#include "hal/common/plant_model.hpp"

#include "core/fixed/fixed_math.hpp"

namespace hal {
namespace {

constexpr std::int64_t kUsPerS = 1000000;

// Two's-complement wrap of a count to a binary angle (angles are modulo a turn).
core::BinaryAngle WrapCounts(std::int64_t counts) {
  return {static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(counts)))};
}

}  // namespace

void PlantModel::Init(const core::ExcavatorParams& params, const PlantConfig& config,
                      const core::JointAngles& initial) {
  params_ = params;
  config_ = config;
  actual_ = initial;
  last_reading_ = initial;
  encoder_offset_ = 0;
  rng_ = config.noise_seed == 0 ? 0x9E3779B9u : config.noise_seed;
}

void PlantModel::Step(const core::JointAngles& setpoint, bool moving, std::uint32_t period_us,
                      std::uint32_t next_cycle) {
  if (!moving) return;  // valves centred: the cylinders hold
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    if (j == config_.fault.joint && FaultActive(PlantFaultKind::kJointSeized, next_cycle)) continue;
    const std::int64_t error = core::SubWrap(setpoint.q[j], actual_.q[j]).raw;
    // First-order lag: move error * dt / τ this period (all of it if τ <= dt).
    std::int64_t step = error;
    if (config_.lag_time_constant_us > period_us) {
      step = error * static_cast<std::int64_t>(period_us) / config_.lag_time_constant_us;
    }
    const std::int64_t limit = std::int64_t{params_.joint_rate_max_per_s[j].raw} * period_us / kUsPerS;
    if (step > limit) step = limit;
    if (step < -limit) step = -limit;
    actual_.q[j] = core::AddWrap(actual_.q[j], {static_cast<std::int32_t>(step)});
  }
}

core::JointAngles PlantModel::Measure(std::uint32_t cycle) {
  core::JointAngles m = actual_;
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    std::int64_t v = m.q[j].raw;
    if (config_.noise_amplitude > 0) {
      // xorshift32: deterministic on every platform.
      rng_ ^= rng_ << 13;
      rng_ ^= rng_ >> 17;
      rng_ ^= rng_ << 5;
      const std::int64_t span = 2 * std::int64_t{config_.noise_amplitude} + 1;
      v += static_cast<std::int64_t>(rng_ % static_cast<std::uint64_t>(span)) - config_.noise_amplitude;
    }
    if (config_.encoder_lsb > 1) {
      // Encoders report whole steps: round towards -inf to a multiple of the LSB.
      const std::int64_t lsb = config_.encoder_lsb;
      v = (v >= 0 ? v / lsb : -((-v + lsb - 1) / lsb)) * lsb;
    }
    m.q[j] = {core::fx::SaturateToInt32(v)};
  }
  // The injected encoder fault, after the noise so that the noise sequence
  // (and every other joint's reading) is that of the healthy plant.
  const std::uint32_t j = config_.fault.joint;
  if (FaultActive(PlantFaultKind::kEncoderJump, cycle)) {
    encoder_offset_ = config_.fault.magnitude;
  } else if (FaultActive(PlantFaultKind::kEncoderDrift, cycle)) {
    // Kept modulo a turn, so a long drift never overflows.
    encoder_offset_ = WrapCounts(encoder_offset_ + config_.fault.magnitude).raw;
  }
  if (j < core::kJointCount) {
    m.q[j] = core::AddWrap(m.q[j], WrapCounts(encoder_offset_));
    if (FaultActive(PlantFaultKind::kEncoderStuck, cycle)) m.q[j] = last_reading_.q[j];
  }
  last_reading_ = m;
  return m;
}

}  // namespace hal
