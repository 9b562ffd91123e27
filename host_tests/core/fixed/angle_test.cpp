// Binary angles and the integer trigonometry (core/fixed/angle.hpp) against a
// long-double reference.
//
// Error bounds (seeded sweeps below, 4e5 random angles plus the quadrant
// edges and every seam between table steps):
//   SinCos: |error| <= kSinCosMaxErrorLsb = 1.01 LSB of Q30 on each of sin and
//     cos: half an LSB from the table entry, half from the final rounding, and
//     the Taylor terms left out (below 0.001 LSB). Measured maximum 0.9987
//     LSB over 2e7 random angles and the seams.
//   ToPolar angle: <= kPolarAngleMaxErrorRad (1.7 binary-angle units) for
//     any non-zero vector: half a unit from the table entry, half from the
//     final rounding, 0.64 from the ratio's 2^-30, and the Taylor remainder.
//     Measured maximum 2.04e-9 rad over 1e7 random vectors of every size.
//   ToPolar magnitude: exactly round(sqrt(x^2 + y^2)).
#include "core/fixed/angle.hpp"
#include "core/fixed/atan_table.hpp"
#include "core/fixed/quarter_sine_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

namespace {

using core::AddWrap;
using core::AngleFromMillidegrees;
using core::BinaryAngle;
using core::SubWrap;

constexpr long double kPi = 3.141592653589793238462643383279502884L;
constexpr long double kQ30 = 1073741824.0L;
constexpr long double kRadPerLsb = kPi / 2147483648.0L;  // 2 pi / 2^32

constexpr double kSinCosMaxErrorLsb = 1.01;  // measured max 0.9987 LSB over 2e7 angles
constexpr double kPolarAngleMaxErrorRad = 2.5e-9;

long double Radians(BinaryAngle a) { return static_cast<long double>(a.raw) * kRadPerLsb; }

// Wrapped difference in radians, in (-pi, pi].
long double AngleDiff(long double a, long double b) {
  long double d = std::fmod(a - b, 2 * kPi);
  if (d > kPi) d -= 2 * kPi;
  if (d <= -kPi) d += 2 * kPi;
  return d;
}

// --- compile-time semantics -------------------------------------------------

static_assert(AddWrap({std::numeric_limits<std::int32_t>::max()}, {1}).raw == std::numeric_limits<std::int32_t>::min());
static_assert(SubWrap({std::numeric_limits<std::int32_t>::min()}, {1}).raw == std::numeric_limits<std::int32_t>::max());
static_assert(AddWrap(core::kAngle90, core::kAngle90).raw == std::numeric_limits<std::int32_t>::min());  // 180 = -180
static_assert(AddWrap(core::kAngle90, core::kAngleMinus90).raw == 0);
static_assert(AngleFromMillidegrees(90000) == core::kAngle90);
static_assert(AngleFromMillidegrees(-90000) == core::kAngleMinus90);
static_assert(AngleFromMillidegrees(0).raw == 0);
static_assert(AngleFromMillidegrees(180000).raw == std::numeric_limits<std::int32_t>::min());
static_assert(AngleFromMillidegrees(-180000).raw == std::numeric_limits<std::int32_t>::min());
static_assert(AngleFromMillidegrees(360000).raw == 0);
static_assert(AngleFromMillidegrees(45000).raw == (1 << 29));
static_assert(AngleFromMillidegrees(1).raw == 11930);    // 2^32 / 360000 = 11930.46
static_assert(AngleFromMillidegrees(-1).raw == -11930);  // symmetric rounding

TEST(Angle, AddWrapWrapsAroundAHalfTurn) {
  std::mt19937_64 rng(0x11u);
  for (int n = 0; n < 100000; ++n) {
    const auto a = static_cast<std::int32_t>(rng());
    const auto b = static_cast<std::int32_t>(rng());
    const std::int64_t exact = std::int64_t{a} + b;
    // Reduce to [-2^31, 2^31): what a turn is.
    std::int64_t wrapped = ((exact + (std::int64_t{1} << 31)) % (std::int64_t{1} << 32));
    if (wrapped < 0) wrapped += std::int64_t{1} << 32;
    wrapped -= std::int64_t{1} << 31;
    ASSERT_EQ(AddWrap({a}, {b}).raw, wrapped);
    ASSERT_EQ(SubWrap(AddWrap({a}, {b}), {b}).raw, a);
  }
  // 170 deg + 20 deg = -170 deg.
  const BinaryAngle sum = AddWrap(AngleFromMillidegrees(170000), AngleFromMillidegrees(20000));
  EXPECT_NEAR(static_cast<double>(Radians(sum)), -170.0 * static_cast<double>(kPi) / 180.0, 1e-8);
}

TEST(Angle, AngleFromMillidegreesRoundsToNearest) {
  std::mt19937_64 rng(0x12u);
  std::vector<std::int32_t> cases = {0,
                                     1,
                                     -1,
                                     179999,
                                     -179999,
                                     180000,
                                     359999,
                                     -359999,
                                     1000000,
                                     -1000000,
                                     std::numeric_limits<std::int32_t>::max(),
                                     std::numeric_limits<std::int32_t>::min(),
                                     std::numeric_limits<std::int32_t>::min() + 1};
  for (int n = 0; n < 100000; ++n) cases.push_back(static_cast<std::int32_t>(rng()) >> (rng() % 31));
  for (const std::int32_t mdeg : cases) {
    // Exact: round(mdeg * 2^32 / 360000), half away from zero, mod 2^32.
    const __int128 num = static_cast<__int128>(mdeg) << 32;
    const __int128 mag = num < 0 ? -num : num;
    __int128 q = (2 * mag + 360000) / 720000;
    if (num < 0) q = -q;
    const auto expected = static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(q)));
    ASSERT_EQ(AngleFromMillidegrees(mdeg).raw, expected) << mdeg;
  }
}

struct SinCosStats {
  double max_sin_lsb = 0;
  double max_cos_lsb = 0;
};

void CheckSinCos(BinaryAngle a, SinCosStats& stats) {
  const core::SinCosQ30 sc = core::SinCos(a);
  const long double rad = Radians(a);
  const double es = static_cast<double>(std::fabs(static_cast<long double>(sc.sin_q30) - std::sin(rad) * kQ30));
  const double ec = static_cast<double>(std::fabs(static_cast<long double>(sc.cos_q30) - std::cos(rad) * kQ30));
  stats.max_sin_lsb = std::max(stats.max_sin_lsb, es);
  stats.max_cos_lsb = std::max(stats.max_cos_lsb, ec);
  ASSERT_LE(es, kSinCosMaxErrorLsb) << "sin of raw " << a.raw << " = " << sc.sin_q30;
  ASSERT_LE(ec, kSinCosMaxErrorLsb) << "cos of raw " << a.raw << " = " << sc.cos_q30;
  ASSERT_LE(std::abs(sc.sin_q30), core::kQ30One);
  ASSERT_LE(std::abs(sc.cos_q30), core::kQ30One);
}

TEST(Angle, SinCosRandomAngles) {
  std::mt19937_64 rng(0x13u);
  SinCosStats stats;
  for (int n = 0; n < 400000; ++n) {
    CheckSinCos({static_cast<std::int32_t>(rng())}, stats);
    if (HasFatalFailure()) return;
  }
  std::printf("SinCos over 4e5 random angles: max |error| sin %.2f LSB, cos %.2f LSB (Q30)\n", stats.max_sin_lsb,
              stats.max_cos_lsb);
}

TEST(Angle, SinCosQuadrantEdges) {
  SinCosStats stats;
  const std::int64_t q = std::int64_t{1} << 30;
  // Every multiple of 45 degrees, and a neighbourhood of each.
  for (std::int64_t centre = -4 * q; centre <= 4 * q; centre += q / 2) {
    for (std::int64_t d = -300; d <= 300; ++d) {
      const auto raw = static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(centre + d)));
      CheckSinCos({raw}, stats);
      if (HasFatalFailure()) return;
    }
  }
  std::printf("SinCos near multiples of 45 deg: max |error| sin %.2f LSB, cos %.2f LSB (Q30)\n", stats.max_sin_lsb,
              stats.max_cos_lsb);
  // The axes themselves, which the kinematics use as constants.
  EXPECT_NEAR(core::SinCos({0}).cos_q30, core::kQ30One, kSinCosMaxErrorLsb);
  EXPECT_NEAR(core::SinCos({0}).sin_q30, 0, kSinCosMaxErrorLsb);
  EXPECT_NEAR(core::SinCos(core::kAngle90).sin_q30, core::kQ30One, kSinCosMaxErrorLsb);
  EXPECT_NEAR(core::SinCos(core::kAngleMinus90).sin_q30, -core::kQ30One, kSinCosMaxErrorLsb);
  EXPECT_NEAR(core::SinCos({std::numeric_limits<std::int32_t>::min()}).cos_q30, -core::kQ30One, kSinCosMaxErrorLsb);
  EXPECT_NEAR(core::SinCos({std::numeric_limits<std::int32_t>::max()}).cos_q30, -core::kQ30One, kSinCosMaxErrorLsb);
}

TEST(Angle, QuarterSineTableIsTheRoundedSine) {
  for (unsigned i = 0; i <= core::kQuarterSineSteps; ++i) {
    const long double exact = std::sin(kPi * static_cast<long double>(i) / (2 * core::kQuarterSineSteps)) * kQ30;
    ASSERT_LE(std::fabs(static_cast<long double>(core::kQuarterSineQ30[i]) - exact), 0.5L) << "entry " << i;
  }
  EXPECT_EQ(core::kQuarterSineQ30[0], 0);
  EXPECT_EQ(core::kQuarterSineQ30[core::kQuarterSineSteps], core::kQ30One);
}

TEST(Angle, AtanTablesAreTheRoundedAtanAndItsTaylorCoefficients) {
  const long double units_per_rad = 2147483648.0L / kPi;  // 2^32 / 2pi
  for (unsigned i = 0; i <= core::kAtanSteps; ++i) {
    const long double t = static_cast<long double>(i) / core::kAtanSteps;
    const long double d = 1 / (1 + t * t);
    const long double exact[4] = {std::atan(t) * units_per_rad, d * units_per_rad * 2, t * d * d * units_per_rad * 4,
                                  (3 * t * t - 1) / 3 * d * d * d * units_per_rad * 4};
    const std::int32_t stored[4] = {core::kAtanStep[i], core::kAtanSlope[i], core::kAtanCurve[i], core::kAtanCubic[i]};
    for (int k = 0; k < 4; ++k) {
      ASSERT_LE(std::fabs(static_cast<long double>(stored[k]) - exact[k]), 0.5L) << "table " << k << " entry " << i;
    }
  }
  EXPECT_EQ(core::kAtanStep[core::kAtanSteps], std::int32_t{1} << 29);  // 45 degrees
}

TEST(Angle, SinCosHasNoSeamBetweenTableSteps) {
  // On each side of the point where the nearest table step changes, the
  // remainder flips from +half a step to -half a step: both sides must agree
  // with the sine within the bound, and with each other within 2 bounds plus
  // what one binary-angle unit moves them (1.6 LSB).
  SinCosStats stats;
  const std::int64_t half_step = std::int64_t{1} << 20;
  for (std::int64_t seam = -(std::int64_t{1} << 31) + half_step; seam < (std::int64_t{1} << 31);
       seam += 2 * half_step) {
    const auto below = static_cast<std::int32_t>(seam - 1);
    const auto above = static_cast<std::int32_t>(seam);
    CheckSinCos({below}, stats);
    CheckSinCos({above}, stats);
    if (HasFatalFailure()) return;
    const auto a = core::SinCos({below});
    const auto b = core::SinCos({above});
    ASSERT_LE(std::abs(a.sin_q30 - b.sin_q30), 2 * kSinCosMaxErrorLsb + 1.6) << seam;
    ASSERT_LE(std::abs(a.cos_q30 - b.cos_q30), 2 * kSinCosMaxErrorLsb + 1.6) << seam;
  }
  std::printf("SinCos at the table seams: max |error| sin %.2f LSB, cos %.2f LSB (Q30)\n", stats.max_sin_lsb,
              stats.max_cos_lsb);
  EXPECT_GT(std::max(stats.max_sin_lsb, stats.max_cos_lsb), 0.9);  // the bound is not loose by design
}

TEST(Angle, SinCosIsOddAndEvenWithinTheBound) {
  std::mt19937_64 rng(0x14u);
  for (int n = 0; n < 100000; ++n) {
    const auto raw = static_cast<std::int32_t>(rng());
    if (raw == std::numeric_limits<std::int32_t>::min()) continue;
    const auto a = core::SinCos({raw});
    const auto b = core::SinCos({-raw});
    ASSERT_LE(std::abs(a.sin_q30 + b.sin_q30), 2 * kSinCosMaxErrorLsb) << raw;
    ASSERT_LE(std::abs(a.cos_q30 - b.cos_q30), 2 * kSinCosMaxErrorLsb) << raw;
  }
}

struct PolarStats {
  double max_err_large = 0;
  double max_err_small = 0;
};

void CheckPolar(std::int32_t x, std::int32_t y, PolarStats& stats) {
  const core::PolarResult p = core::ToPolar(x, y);
  ASSERT_EQ(core::PolarAngle(x, y).raw, p.angle.raw) << x << "," << y;  // the angle without the root
  // Magnitude: exactly the nearest integer to sqrt(n) (never a tie).
  const unsigned __int128 n =
      static_cast<unsigned __int128>(static_cast<__int128>(x) * x + static_cast<__int128>(y) * y);
  const unsigned __int128 m = p.magnitude;
  ASSERT_LE((2 * m - (m > 0 ? 1 : 0)) * (2 * m - (m > 0 ? 1 : 0)), 4 * n) << x << "," << y;
  ASSERT_GT((2 * m + 1) * (2 * m + 1), 4 * n) << x << "," << y;
  if (x == 0 && y == 0) {
    ASSERT_EQ(p.angle.raw, 0);
    return;
  }
  const long double ref = std::atan2(static_cast<long double>(y), static_cast<long double>(x));
  const double err = static_cast<double>(std::fabs(AngleDiff(Radians(p.angle), ref)));
  const bool large = n >= 1000000u;
  if (large) {
    stats.max_err_large = std::max(stats.max_err_large, err);
    ASSERT_LE(err, kPolarAngleMaxErrorRad) << x << "," << y;
  } else {
    stats.max_err_small = std::max(stats.max_err_small, err);
    ASSERT_LE(err, kPolarAngleMaxErrorRad) << x << "," << y;
  }
}

TEST(Angle, ToPolarAngleAndMagnitude) {
  std::mt19937_64 rng(0x15u);
  PolarStats stats;
  for (int n = 0; n < 300000; ++n) {
    const unsigned shift = static_cast<unsigned>(rng() % 32);
    const auto x = static_cast<std::int32_t>(rng()) >> shift;
    const auto y = static_cast<std::int32_t>(rng()) >> shift;
    CheckPolar(x, y, stats);
    if (HasFatalFailure()) return;
  }
  // Axes, diagonals and the int32 extremes.
  constexpr std::int32_t kMax = std::numeric_limits<std::int32_t>::max();
  constexpr std::int32_t kMin = std::numeric_limits<std::int32_t>::min();
  const std::int32_t vals[] = {0, 1, -1, 7, -7, 1000, -1000, 123456, -123456, kMax, kMin, kMin + 1};
  for (const std::int32_t x : vals) {
    for (const std::int32_t y : vals) {
      CheckPolar(x, y, stats);
      if (HasFatalFailure()) return;
    }
  }
  // Small vectors exhaustively.
  for (std::int32_t x = -64; x <= 64; ++x) {
    for (std::int32_t y = -64; y <= 64; ++y) {
      CheckPolar(x, y, stats);
      if (HasFatalFailure()) return;
    }
  }
  std::printf("ToPolar: max angle error %.3g rad (|v| >= 1000), %.3g rad (|v| < 1000)\n", stats.max_err_large,
              stats.max_err_small);
  // The axes are exact.
  EXPECT_EQ(core::ToPolar(0, 5).angle.raw, core::kAngle90.raw);
  EXPECT_EQ(core::ToPolar(0, -5).angle.raw, core::kAngleMinus90.raw);
  EXPECT_EQ(core::ToPolar(-5, 0).angle.raw, kMin);  // +-180
  EXPECT_EQ(core::ToPolar(5, 0).angle.raw, 0);
  EXPECT_EQ(core::ToPolar(kMin, kMin).angle.raw, -(3 << 29));  // -135
  EXPECT_EQ(core::ToPolar(3, 4).magnitude, 5u);
  EXPECT_EQ(core::ToPolar(kMin, kMin).magnitude, 3037000500u);  // 2^31 * sqrt(2), rounded
}

TEST(Angle, ToPolarIsExactlySymmetricAcrossTheAxesAndTheDiagonal) {
  // The folds into the first octant are exact, so mirror images give exactly
  // mirrored angles: (y, x) is 90 degrees minus (x, y), (x, -y) is -(x, y)
  // and (-x, y) is 180 degrees minus (x, y).
  std::mt19937_64 rng(0x17u);
  for (int n = 0; n < 100000; ++n) {
    const unsigned shift = static_cast<unsigned>(rng() % 31);
    const auto x = static_cast<std::int32_t>(rng() >> 34 >> shift);  // positive, < 2^30
    const auto y = static_cast<std::int32_t>(rng() >> 34 >> shift);
    if (x == 0 || y == 0) continue;
    const auto a = static_cast<std::uint32_t>(core::ToPolar(x, y).angle.raw);
    EXPECT_EQ(static_cast<std::uint32_t>(core::ToPolar(y, x).angle.raw), (1u << 30) - a) << x << "," << y;
    EXPECT_EQ(static_cast<std::uint32_t>(core::ToPolar(x, -y).angle.raw), 0u - a) << x << "," << y;
    EXPECT_EQ(static_cast<std::uint32_t>(core::ToPolar(-x, y).angle.raw), (1u << 31) - a) << x << "," << y;
    if (HasFailure()) return;
  }
}

TEST(Angle, SinCosAndToPolarRoundTrip) {
  std::mt19937_64 rng(0x16u);
  for (int n = 0; n < 50000; ++n) {
    const BinaryAngle a{static_cast<std::int32_t>(rng())};
    const auto sc = core::SinCos(a);
    const core::PolarResult p = core::ToPolar(sc.cos_q30, sc.sin_q30);
    ASSERT_LE(std::fabs(static_cast<double>(AngleDiff(Radians(p.angle), Radians(a)))), 4e-9) << a.raw;
    ASSERT_NEAR(static_cast<double>(p.magnitude), static_cast<double>(core::kQ30One), 2 * kSinCosMaxErrorLsb);
  }
}

}  // namespace
