#include "core/cycle/sensor_plausibility.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {
namespace {

constexpr std::int64_t kUsPerS = 1000000;
constexpr std::uint32_t kMaxPeriodUs = 100000000;  // beyond any sane period; keeps products in int64

std::int64_t Clamp64(std::int64_t v, std::int64_t lo, std::int64_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

// The per-cycle limits, every input bounded first.
struct Limits {
  std::int64_t noise;      // N: |reading - true| <= N
  std::int64_t period_us;  // dt
  std::int64_t lag_us;     // τ_max >= dt
  std::int64_t margin_pct;
  std::int64_t tracking_margin;
  std::uint16_t stuck_cycles;
};

Limits Bounded(const SensorPlausibilityConfig& c, std::uint32_t period_us) {
  Limits l{};
  l.noise = Clamp64(c.sensor_noise.raw, 0, kMaxSensorNoise);
  l.period_us = Clamp64(period_us, 1, kMaxPeriodUs);
  l.lag_us = Clamp64(c.plant_lag_bound_us, l.period_us, kMaxPlantLagBoundUs);
  l.margin_pct = Clamp64(c.rate_margin_pct, 0, kMaxRateMarginPct);
  l.tracking_margin = Clamp64(c.tracking_margin.raw, 0, kMaxSensorNoise);
  l.stuck_cycles =
      c.stuck_cycles < 1 ? std::uint16_t{1} : (c.stuck_cycles > kMaxStuckCycles ? kMaxStuckCycles : c.stuck_cycles);
  return l;
}

// The most a healthy joint moves in one period: the plant's own rate limit,
// floor(rate * dt), the formula hal::PlantModel and the controller share.
std::int64_t MaxStep(const ExcavatorParams& p, std::uint32_t j, const Limits& l) {
  const std::int64_t rate = p.joint_rate_max_per_s[j].raw < 0 ? 0 : p.joint_rate_max_per_s[j].raw;
  return rate * l.period_us / kUsPerS;  // < 2^31 * 10^8 / 10^6
}

// The least a healthy joint closes of an error `issued_error` (as read, so
// the true error is at least issued_error - N) in one period: a first-order
// lag no slower than τ_max closes error * dt / τ_max, unless the rate limit
// binds first.
std::int64_t MinProgress(std::int64_t issued_error, std::int64_t max_step, const Limits& l) {
  const std::int64_t true_error = issued_error - l.noise;
  if (true_error <= 0) return 0;
  const std::int64_t lag_step = true_error * l.period_us / l.lag_us;  // < 2^32 * 10^8
  return lag_step < max_step ? lag_step : max_step;
}

}  // namespace

SensorPlausibilityConfig DefaultSensorPlausibilityConfig() {
  SensorPlausibilityConfig c{};
  c.enabled = true;
  c.sensor_noise = AngleFromMillidegrees(5);
  c.plant_lag_bound_us = 200000;
  c.rate_margin_pct = 25;
  c.tracking_margin = AngleFromMillidegrees(20);
  c.stuck_cycles = 10;
  return c;
}

const char* SensorVerdictName(SensorVerdict verdict) {
  switch (verdict) {
    case SensorVerdict::kPlausible: return "plausible";
    case SensorVerdict::kRateExceeded: return "rate_exceeded";
    case SensorVerdict::kStuck: return "stuck";
    case SensorVerdict::kTrackingError: return "tracking_error";
  }
  return "unknown";
}

SensorVerdict CheckSensorPlausibility(const ExcavatorParams& params, const SensorPlausibilityConfig& config,
                                      std::uint32_t period_us, const JointAngles* issued, const JointAngles* measured,
                                      SensorPlausibilityState& state) {
  if (measured == nullptr || !config.enabled) {
    // Unreadable (the range check latches) or off: nothing to compare the next reading with.
    state = SensorPlausibilityState{};
    return SensorVerdict::kPlausible;
  }
  if (!state.have_previous) {
    state.previous = *measured;
    state.have_previous = true;
    for (auto& c : state.stuck_count) c = 0;
    return SensorVerdict::kPlausible;
  }
  const Limits l = Bounded(config, period_us);
  const std::int64_t two_noise = 2 * l.noise;
  SensorVerdict verdict = SensorVerdict::kPlausible;
  for (std::uint32_t j = 0; j < kJointCount; ++j) {
    const std::int64_t max_step = MaxStep(params, j, l);
    const std::int64_t moved = SubWrap(measured->q[j], state.previous.q[j]).raw;
    // Rate: the plant never moves more than max_step; each reading is off by <= N.
    const std::int64_t rate_limit = max_step * (100 + l.margin_pct) / 100 + two_noise;
    SensorVerdict joint = fx::Abs64(moved) > rate_limit ? SensorVerdict::kRateExceeded : SensorVerdict::kPlausible;
    if (issued == nullptr) {
      state.stuck_count[j] = 0;  // the plant held: nothing to follow
    } else {
      const std::int64_t before = SubWrap(issued->q[j], state.previous.q[j]).raw;  // error when issued
      const std::int64_t after = SubWrap(issued->q[j], measured->q[j]).raw;        // error now
      // Tracking: a first-order lag (any τ, a seized joint too) never ends a
      // period further from its setpoint than it started.
      if (joint == SensorVerdict::kPlausible && fx::Abs64(after) > fx::Abs64(before) + two_noise + l.tracking_margin) {
        joint = SensorVerdict::kTrackingError;
      }
      // Stuck: judged only when the least healthy progress exceeds what two
      // readings' noise can fake (4N), so a frozen or seized joint, whose
      // reading moves by <= 2N, always counts and a healthy one never does.
      const std::int64_t min_progress = MinProgress(fx::Abs64(before), max_step, l) - two_noise;
      if (min_progress > two_noise) {
        const std::int64_t progress = before >= 0 ? moved : -moved;
        if (progress < min_progress) {
          if (state.stuck_count[j] < l.stuck_cycles) ++state.stuck_count[j];
        } else {
          state.stuck_count[j] = 0;
        }
      }
      if (joint == SensorVerdict::kPlausible && state.stuck_count[j] >= l.stuck_cycles) joint = SensorVerdict::kStuck;
    }
    if (verdict == SensorVerdict::kPlausible) verdict = joint;
  }
  state.previous = *measured;
  return verdict;
}

}  // namespace core
