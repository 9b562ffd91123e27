// Sensor plausibility beyond the range check (docs/reliability.md, "Sensor
// plausibility"): per joint, three rules that a healthy first-order plant
// provably never breaks, each a few integer operations:
//
//   rate      |reading - last reading| above the joint's maximum rate (plus
//             a margin) times the period, plus two readings' noise: an
//             encoder jump or spike;
//   stuck     the setpoint issued last cycle is far enough away that the
//             plant, at its slowest lag, must have closed more than two
//             readings' noise of it, and the reading did not: for
//             `stuck_cycles` such cycles (a frozen encoder or a seized joint);
//   tracking  the tracking error to last cycle's setpoint grew, in one cycle,
//             by more than two readings' noise plus a margin: a first-order
//             lag never moves away from its setpoint (a drifting or offset
//             encoder, a joint driven backwards).
//
// Pure and bounded: the caller keeps the state, nothing here allocates, every
// configured value is clamped before it is used.
#pragma once

#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/fixed/angle.hpp"
#include "core/kinematics/excavator_params.hpp"

namespace core {

struct SensorPlausibilityConfig {
  bool enabled;  // false: every reading in range is plausible (tests with teleporting joints)
  // Bound on |reading - true angle|: the encoder's noise plus one step.
  // Clamped to [0, kMaxSensorNoise].
  BinaryAngle sensor_noise;
  // The slowest first-order lag (valve + cylinder) of a healthy joint.
  // Clamped to [period, kMaxPlantLagBoundUs].
  std::uint32_t plant_lag_bound_us;
  // Allowed overspeed over the joint's maximum rate, percent (<= 1000).
  std::uint32_t rate_margin_pct;
  // Allowed growth of the tracking error in one cycle beyond two readings'
  // noise (real hydraulics may overshoot a little). Clamped like the noise.
  BinaryAngle tracking_margin;
  // Judged cycles without progress before a joint counts as stuck
  // (clamped to [1, kMaxStuckCycles]).
  std::uint16_t stuck_cycles;
};

inline constexpr std::int32_t kMaxSensorNoise = std::int32_t{1} << 28;  // 22.5°
inline constexpr std::uint32_t kMaxPlantLagBoundUs = 100000000;         // 100 s
inline constexpr std::uint32_t kMaxRateMarginPct = 1000;
inline constexpr std::uint16_t kMaxStuckCycles = 10000;

// 0.005° noise (a 20-bit encoder's step is 0.00034°), 200 ms lag bound
// (4x the reference plant's 50 ms), 25 % overspeed, 0.02° tracking margin,
// 10 cycles stuck. The reasoning is in docs/reliability.md.
SensorPlausibilityConfig DefaultSensorPlausibilityConfig();

// Which rule a reading broke.
enum class SensorVerdict : std::uint8_t { kPlausible = 0, kRateExceeded, kStuck, kTrackingError };

const char* SensorVerdictName(SensorVerdict verdict);

// What the checks remember between cycles: fixed size.
struct SensorPlausibilityState {
  JointAngles previous;                    // the last valid reading
  std::uint16_t stuck_count[kJointCount];  // consecutive judged cycles without progress
  bool have_previous;
};

// One cycle of the checks. `issued` is the setpoint the plant was driven to
// since `previous` was read (nullptr: no motion was commanded, the plant
// held); `measured` is this cycle's reading (nullptr: unreadable). Updates
// the state and returns the first rule broken, joint by joint.
SensorVerdict CheckSensorPlausibility(const ExcavatorParams& params, const SensorPlausibilityConfig& config,
                                      std::uint32_t period_us, const JointAngles* issued, const JointAngles* measured,
                                      SensorPlausibilityState& state);

}  // namespace core
