// The sensor plausibility checks (core/cycle/sensor_plausibility.hpp) on
// their own: each rule at its boundary, a healthy first-order plant that
// never trips them, and hostile configurations that stay defined.
#include "core/cycle/sensor_plausibility.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>

namespace {

using core::BinaryAngle;
using core::JointAngles;
using core::SensorVerdict;

constexpr std::uint32_t kPeriodUs = 10000;

core::ExcavatorParams Params() {
  core::ExcavatorParams p{};
  const std::int32_t rates_mdeg[] = {60000, 30000, 40000, 60000};
  for (std::uint32_t j = 0; j < core::kJointCount; ++j)
    p.joint_rate_max_per_s[j] = core::AngleFromMillidegrees(rates_mdeg[j]);
  return p;
}

// floor(rate * dt), the plant's own per-cycle limit.
std::int64_t MaxStep(std::uint32_t j) {
  return std::int64_t{Params().joint_rate_max_per_s[j].raw} * kPeriodUs / 1000000;
}

JointAngles Uniform(std::int32_t raw) {
  JointAngles q{};
  for (auto& a : q.q) a = {raw};
  return q;
}

struct Checker {
  core::ExcavatorParams params = Params();
  core::SensorPlausibilityConfig config = core::DefaultSensorPlausibilityConfig();
  core::SensorPlausibilityState state{};

  SensorVerdict Check(const JointAngles* issued, const JointAngles& measured) {
    return core::CheckSensorPlausibility(params, config, kPeriodUs, issued, &measured, state);
  }
  std::int64_t N() const { return config.sensor_noise.raw; }
};

TEST(SensorPlausibility, TheFirstReadingOnlyPrimesTheState) {
  Checker c;
  EXPECT_EQ(c.Check(nullptr, Uniform(123456)), SensorVerdict::kPlausible);
  EXPECT_TRUE(c.state.have_previous);
  EXPECT_EQ(c.state.previous, Uniform(123456));
}

TEST(SensorPlausibility, RateAboveTheJointsMaximumPlusMarginAndNoiseLatches) {
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    Checker c;
    const std::int64_t limit = MaxStep(j) * 125 / 100 + 2 * c.N();
    JointAngles q = Uniform(0);
    ASSERT_EQ(c.Check(nullptr, q), SensorVerdict::kPlausible);
    q.q[j] = {static_cast<std::int32_t>(limit)};  // exactly at the limit: a healthy extreme
    EXPECT_EQ(c.Check(nullptr, q), SensorVerdict::kPlausible) << "joint " << j;
    q.q[j] = {static_cast<std::int32_t>(limit - (limit + 1))};  // back by limit + 1: one count too far
    EXPECT_EQ(c.Check(nullptr, q), SensorVerdict::kRateExceeded) << "joint " << j;
  }
}

TEST(SensorPlausibility, RateWrapsAcrossHalfATurn) {
  Checker c;
  JointAngles q = Uniform(0);
  q.q[core::kSwing] = {std::numeric_limits<std::int32_t>::max() - 1000};
  ASSERT_EQ(c.Check(nullptr, q), SensorVerdict::kPlausible);
  q.q[core::kSwing] = {std::numeric_limits<std::int32_t>::min() + 1000};  // 2001 counts further, across ±180°
  EXPECT_EQ(c.Check(nullptr, q), SensorVerdict::kPlausible);
}

TEST(SensorPlausibility, AReadingThatMovesAwayFromItsSetpointIsATrackingError) {
  Checker c;
  JointAngles q = Uniform(0);
  ASSERT_EQ(c.Check(nullptr, q), SensorVerdict::kPlausible);
  // The setpoint sits 0.1° ahead; the reading may end at most 2N + margin
  // further from it than it started.
  JointAngles sp = q;
  sp.q[core::kBoom] = core::AngleFromMillidegrees(100);
  const std::int64_t allowed = 2 * c.N() + c.config.tracking_margin.raw;
  JointAngles away = q;
  away.q[core::kBoom] = {static_cast<std::int32_t>(-allowed)};
  Checker edge = c;
  EXPECT_EQ(edge.Check(&sp, away), SensorVerdict::kPlausible);
  away.q[core::kBoom] = {static_cast<std::int32_t>(-allowed - 1)};
  EXPECT_EQ(c.Check(&sp, away), SensorVerdict::kTrackingError);
}

TEST(SensorPlausibility, OvershootingToTheOtherSideBeyondTheStartIsATrackingError) {
  Checker c;
  JointAngles q = Uniform(0);
  ASSERT_EQ(c.Check(nullptr, q), SensorVerdict::kPlausible);
  JointAngles sp = q;
  sp.q[core::kStick] = core::AngleFromMillidegrees(100);
  // 0.1° before, and 0.1° + 2N + margin + 1 beyond the setpoint after.
  JointAngles beyond = q;
  beyond.q[core::kStick] = {
      static_cast<std::int32_t>(2 * sp.q[core::kStick].raw + 2 * c.N() + c.config.tracking_margin.raw + 1)};
  EXPECT_EQ(c.Check(&sp, beyond), SensorVerdict::kTrackingError);
}

// The error at which the stuck rule starts judging: the least progress a
// plant at the lag bound makes, less 2N, must exceed 2N.
std::int64_t JudgedError(const Checker& c) {
  const std::int64_t lag = c.config.plant_lag_bound_us;
  return c.N() + (4 * c.N() + 1) * lag / kPeriodUs + 1;
}

TEST(SensorPlausibility, AFrozenReadingFarFromItsSetpointLatchesAfterStuckCycles) {
  Checker c;
  const JointAngles frozen = Uniform(0);
  ASSERT_EQ(c.Check(nullptr, frozen), SensorVerdict::kPlausible);
  JointAngles sp = frozen;
  sp.q[core::kBucket] = {static_cast<std::int32_t>(JudgedError(c) + 10)};
  for (std::uint16_t i = 1; i < c.config.stuck_cycles; ++i) {
    ASSERT_EQ(c.Check(&sp, frozen), SensorVerdict::kPlausible) << "cycle " << i;
  }
  EXPECT_EQ(c.Check(&sp, frozen), SensorVerdict::kStuck);
}

TEST(SensorPlausibility, AFrozenReadingNearItsSetpointIsNotJudged) {
  Checker c;
  const JointAngles frozen = Uniform(0);
  ASSERT_EQ(c.Check(nullptr, frozen), SensorVerdict::kPlausible);
  JointAngles sp = frozen;
  sp.q[core::kBucket] = {
      static_cast<std::int32_t>(JudgedError(c) - 2 * c.N() * c.config.plant_lag_bound_us / kPeriodUs)};
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(c.Check(&sp, frozen), SensorVerdict::kPlausible) << "cycle " << i;
  EXPECT_EQ(c.state.stuck_count[core::kBucket], 0);
}

TEST(SensorPlausibility, ProgressAsTheLagBoundAllowsResetsTheStuckCount) {
  Checker c;
  JointAngles m = Uniform(0);
  ASSERT_EQ(c.Check(nullptr, m), SensorVerdict::kPlausible);
  JointAngles sp = m;
  sp.q[core::kBoom] = {static_cast<std::int32_t>(4 * JudgedError(c))};
  for (std::uint16_t i = 1; i < c.config.stuck_cycles; ++i) ASSERT_EQ(c.Check(&sp, m), SensorVerdict::kPlausible);
  ASSERT_EQ(c.state.stuck_count[core::kBoom], c.config.stuck_cycles - 1);
  // The least a plant at the lag bound closes, less two readings' noise.
  const std::int64_t error = sp.q[core::kBoom].raw - m.q[core::kBoom].raw;
  const std::int64_t least = (error - c.N()) * kPeriodUs / c.config.plant_lag_bound_us - 2 * c.N();
  m.q[core::kBoom] = {static_cast<std::int32_t>(least)};
  EXPECT_EQ(c.Check(&sp, m), SensorVerdict::kPlausible);
  EXPECT_EQ(c.state.stuck_count[core::kBoom], 0);
}

TEST(SensorPlausibility, AHoldOrAnUnreadableSensorForgetsTheCount) {
  Checker c;
  const JointAngles frozen = Uniform(0);
  ASSERT_EQ(c.Check(nullptr, frozen), SensorVerdict::kPlausible);
  JointAngles sp = frozen;
  sp.q[core::kSwing] = {static_cast<std::int32_t>(2 * JudgedError(c))};
  for (std::uint16_t i = 1; i < c.config.stuck_cycles; ++i) ASSERT_EQ(c.Check(&sp, frozen), SensorVerdict::kPlausible);
  EXPECT_EQ(c.Check(nullptr, frozen), SensorVerdict::kPlausible);  // the plant held
  EXPECT_EQ(c.state.stuck_count[core::kSwing], 0);
  for (std::uint16_t i = 1; i < c.config.stuck_cycles; ++i) ASSERT_EQ(c.Check(&sp, frozen), SensorVerdict::kPlausible);
  EXPECT_EQ(core::CheckSensorPlausibility(c.params, c.config, kPeriodUs, &sp, nullptr, c.state),
            SensorVerdict::kPlausible);
  EXPECT_FALSE(c.state.have_previous);
}

TEST(SensorPlausibility, DisabledChecksPassAnything) {
  Checker c;
  c.config.enabled = false;
  EXPECT_EQ(c.Check(nullptr, Uniform(0)), SensorVerdict::kPlausible);
  EXPECT_EQ(c.Check(nullptr, Uniform(1 << 30)), SensorVerdict::kPlausible);
}

// A plant as hal::PlantModel models it: a rate-limited first-order lag,
// readings off by at most `noise` (< N), setpoints that step at most the
// joint's rate from the last setpoint while it tracks (1°) or else from the
// reading (the controller's rule), held now and then. Returns the first
// verdict that is not kPlausible.
SensorVerdict RunPlant(std::mt19937_64& rng, std::int64_t lag_us, std::int64_t noise, int cycles) {
  Checker c;
  std::uniform_int_distribution<std::int64_t> jitter(-noise, noise);
  std::int64_t actual[core::kJointCount] = {0, 100000000, -200000000, 300000000};
  JointAngles sp{};
  bool moving = false;
  auto read = [&] {
    JointAngles m{};
    for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
      const std::int64_t v = actual[j] + jitter(rng);
      m.q[j] = {static_cast<std::int32_t>((v >= 0 ? v / 4096 : -((-v + 4095) / 4096)) * 4096)};
    }
    return m;
  };
  JointAngles m = read();
  SensorVerdict v = c.Check(nullptr, m);
  for (int cycle = 0; cycle < cycles && v == SensorVerdict::kPlausible; ++cycle) {
    const bool hold = std::uniform_int_distribution<int>(0, 99)(rng) == 0;
    JointAngles next = m;
    for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
      const std::int64_t base =
          moving && std::abs(std::int64_t{sp.q[j].raw} - m.q[j].raw) <= core::AngleFromMillidegrees(1000).raw
              ? sp.q[j].raw
              : m.q[j].raw;
      const std::int64_t step = std::uniform_int_distribution<std::int64_t>(-MaxStep(j), MaxStep(j))(rng);
      next.q[j] = {static_cast<std::int32_t>(base + step)};
    }
    moving = !hold;
    if (moving) sp = next;
    for (std::uint32_t j = 0; moving && j < core::kJointCount; ++j) {
      const std::int64_t error = std::int64_t{sp.q[j].raw} - actual[j];
      std::int64_t step = lag_us > kPeriodUs ? error * kPeriodUs / lag_us : error;
      actual[j] += std::clamp(step, -MaxStep(j), MaxStep(j));
    }
    m = read();
    v = c.Check(moving ? &sp : nullptr, m);
  }
  return v;
}

TEST(SensorPlausibility, AHealthyFirstOrderPlantNeverTrips) {
  std::mt19937_64 rng(7);
  const Checker defaults;
  for (int run = 0; run < 40; ++run) {
    const std::int64_t lag_us = std::uniform_int_distribution<std::int64_t>(0, defaults.config.plant_lag_bound_us)(rng);
    const std::int64_t noise = std::uniform_int_distribution<std::int64_t>(0, defaults.N() - 4096)(rng);
    EXPECT_EQ(RunPlant(rng, lag_us, noise, 3000), SensorVerdict::kPlausible)
        << "run " << run << " lag " << lag_us << " noise " << noise;
  }
}

// The same harness can fail: a plant four times slower than the bound does
// not follow as a healthy one must.
TEST(SensorPlausibility, APlantSlowerThanTheLagBoundCountsAsStuck) {
  std::mt19937_64 rng(8);
  const Checker defaults;
  EXPECT_EQ(RunPlant(rng, 4 * defaults.config.plant_lag_bound_us, 0, 3000), SensorVerdict::kStuck);
}

TEST(SensorPlausibility, HostileConfigurationsStayDefined) {
  const std::int32_t extremes[] = {std::numeric_limits<std::int32_t>::min(), -1, 0, 1,
                                   std::numeric_limits<std::int32_t>::max()};
  for (const std::int32_t e : extremes) {
    Checker c;
    c.config.sensor_noise = {e};
    c.config.tracking_margin = {e};
    c.config.plant_lag_bound_us = static_cast<std::uint32_t>(e);
    c.config.rate_margin_pct = static_cast<std::uint32_t>(e);
    c.config.stuck_cycles = static_cast<std::uint16_t>(e);
    for (auto& r : c.params.joint_rate_max_per_s) r = {e};
    const std::uint32_t periods[] = {0, 1, kPeriodUs, std::numeric_limits<std::uint32_t>::max()};
    for (const std::uint32_t period : periods) {
      JointAngles a = Uniform(e), b = Uniform(~e);
      core::CheckSensorPlausibility(c.params, c.config, period, nullptr, &a, c.state);
      for (int i = 0; i < 3; ++i) {
        core::CheckSensorPlausibility(c.params, c.config, period, &a, &b, c.state);
        core::CheckSensorPlausibility(c.params, c.config, period, &b, &a, c.state);
      }
    }
  }
}

TEST(SensorPlausibility, VerdictsHaveNames) {
  EXPECT_STREQ(core::SensorVerdictName(SensorVerdict::kPlausible), "plausible");
  EXPECT_STREQ(core::SensorVerdictName(SensorVerdict::kRateExceeded), "rate_exceeded");
  EXPECT_STREQ(core::SensorVerdictName(SensorVerdict::kStuck), "stuck");
  EXPECT_STREQ(core::SensorVerdictName(SensorVerdict::kTrackingError), "tracking_error");
}

}  // namespace
