// Rotations, poses and µm vectors (core/fixed/rotation.hpp, length.hpp)
// against exact integer and double references.
//
// Documented error bounds, asserted here:
//   Rotate and Multiply are the exact sum of products rounded half away
//   from zero (0.5 LSB), then saturated: checked bit for bit with __int128.
//   Against a true rotation by the same angle (double), Rotate of a vector
//   of length L µm is within 0.5 + 3 * L * kSinCosMaxErrorLsb / 2^30 µm per
//   component: the matrix entries carry SinCos's error. Poses composed from
//   up to four SinCos rotations stay within kComposeMaxErrorUm of the double
//   composition for vectors up to 20 m.
#include "core/fixed/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "core/fixed/length.hpp"

namespace {

using core::Mat3Q30;
using core::PoseUm;
using core::Vec3Um;

constexpr double kQ30 = 1073741824.0;
constexpr double kSinCosMaxErrorLsb = 1.01;  // see angle_test.cpp
constexpr double kComposeMaxErrorUm = 3.0;

using i128 = __int128;

std::int32_t ExactRoundSat(i128 sum) {
  const i128 den = i128{1} << 30;
  const i128 mag = sum < 0 ? -sum : sum;
  i128 q = (2 * mag + den) / (2 * den);
  if (sum < 0) q = -q;
  if (q > INT32_MAX) return INT32_MAX;
  if (q < INT32_MIN) return INT32_MIN;
  return static_cast<std::int32_t>(q);
}

Mat3Q30 RandomRotation(std::mt19937_64& rng) {
  const core::BinaryAngle a{static_cast<std::int32_t>(rng())};
  const core::BinaryAngle b{static_cast<std::int32_t>(rng())};
  return core::Multiply(core::RotationZ(core::SinCos(a)), core::RotationPitchUp(core::SinCos(b)));
}

struct Rot {
  double m[3][3];
};

Rot TrueRotationZ(double a) { return {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}}; }
Rot TruePitchUp(double a) { return {{{std::cos(a), 0, -std::sin(a)}, {0, 1, 0}, {std::sin(a), 0, std::cos(a)}}}; }
Rot Mul(const Rot& a, const Rot& b) {
  Rot r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r.m[i][j] += a.m[i][k] * b.m[k][j];
  return r;
}
void Apply(const Rot& r, const double v[3], double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = r.m[i][0] * v[0] + r.m[i][1] * v[1] + r.m[i][2] * v[2];
}
double RadiansOf(core::BinaryAngle a) { return static_cast<double>(a.raw) * (M_PI / 2147483648.0); }

// --- compile-time semantics -------------------------------------------------

constexpr Vec3Um kV{1000, -2000, 3000};
static_assert(core::Rotate(core::kIdentityQ30, kV) == kV);
static_assert(core::Multiply(core::kIdentityQ30, core::kIdentityQ30) == core::kIdentityQ30);
// A quarter turn about z, built from exact constants: x -> y.
constexpr Mat3Q30 kQuarterZ = core::RotationZ({core::kQ30One, 0});
static_assert(core::Rotate(kQuarterZ, Vec3Um{5, 0, 0}) == Vec3Um{0, 5, 0});
// Pitch up by 90 degrees sends x to +z (the excavator convention).
constexpr Mat3Q30 kPitch90 = core::RotationPitchUp({core::kQ30One, 0});
static_assert(core::Rotate(kPitch90, Vec3Um{7, 0, 0}) == Vec3Um{0, 0, 7});
// Halves round away from zero: 0.5 * 3 = 1.5 -> 2, and -1.5 -> -2.
constexpr Mat3Q30 kHalf = {{{core::kQ30One / 2, 0, 0}, {0, core::kQ30One / 2, 0}, {0, 0, core::kQ30One / 2}}};
static_assert(core::Rotate(kHalf, Vec3Um{3, -3, 1}) == Vec3Um{2, -2, 1});
static_assert(core::Apply(PoseUm{core::kIdentityQ30, {10, 20, 30}}, Vec3Um{1, 2, 3}) == Vec3Um{11, 22, 33});
static_assert(core::Compose(PoseUm{kQuarterZ, {100, 0, 0}}, PoseUm{core::kIdentityQ30, {5, 0, 0}}).translation_um ==
              Vec3Um{100, 5, 0});
static_assert(core::Add(Vec3Um{INT32_MAX, 0, INT32_MIN}, Vec3Um{1, 1, -1}) == Vec3Um{INT32_MAX, 1, INT32_MIN});
static_assert(core::Sub(Vec3Um{INT32_MIN, 0, 0}, Vec3Um{1, 0, 0}) == Vec3Um{INT32_MIN, 0, 0});
static_assert(core::NormSquaredUm2(Vec3Um{3, 4, 12}) == 169);
static_assert(core::NormCeilUm(Vec3Um{3, 4, 12}) == 13);
static_assert(core::NormCeilUm(Vec3Um{1, 1, 1}) == 2);  // sqrt(3) rounded up
static_assert(core::NormSquaredUm2(Vec3Um{INT32_MIN, INT32_MIN, INT32_MIN}) == 3 * (std::uint64_t{1} << 62));
static_assert(core::MaxAbsComponentUm(Vec3Um{-7, 3, 5}) == 7);
static_assert(core::MaxAbsComponentUm(Vec3Um{0, INT32_MIN, 5}) == 2147483648u);
static_assert(core::IsZero(Vec3Um{0, 0, 0}) && !core::IsZero(Vec3Um{0, 0, 1}));

TEST(Rotation, RotateIsTheExactRoundedProduct) {
  std::mt19937_64 rng(0x21u);
  for (int n = 0; n < 200000; ++n) {
    // Proper rotations and arbitrary Q30 matrices with |entries| <= 1.
    Mat3Q30 r{};
    if (n % 2 == 0) {
      r = RandomRotation(rng);
    } else {
      for (auto& row : r.m)
        for (auto& e : row) {
          const std::uint64_t span = 2 * std::uint64_t{core::kQ30One} + 1;
          e = static_cast<std::int32_t>(static_cast<std::int64_t>(rng() % span) - core::kQ30One);
        }
    }
    const unsigned shift = static_cast<unsigned>(rng() % 32);
    const Vec3Um v{static_cast<std::int32_t>(rng()) >> shift, static_cast<std::int32_t>(rng()) >> shift,
                   static_cast<std::int32_t>(rng()) >> shift};
    const Vec3Um out = core::Rotate(r, v);
    const std::int32_t* o[3] = {&out.x, &out.y, &out.z};
    for (int i = 0; i < 3; ++i) {
      const i128 sum = i128{r.m[i][0]} * v.x + i128{r.m[i][1]} * v.y + i128{r.m[i][2]} * v.z;
      ASSERT_EQ(*o[i], ExactRoundSat(sum)) << "row " << i << " case " << n;
    }
  }
}

TEST(Rotation, RotateSaturatesInsteadOfWrapping) {
  // Entries of magnitude 1 on a row and extreme components: the exact sum
  // is 3 * 2^31 * 2^30, well beyond int32 after the shift.
  const Mat3Q30 ones = {{{core::kQ30One, core::kQ30One, core::kQ30One},
                         {-core::kQ30One, -core::kQ30One, -core::kQ30One},
                         {core::kQ30One, 0, 0}}};
  const Vec3Um big{INT32_MAX, INT32_MAX, INT32_MAX};
  EXPECT_EQ(core::Rotate(ones, big), (Vec3Um{INT32_MAX, INT32_MIN, INT32_MAX}));
  const Vec3Um low{INT32_MIN, INT32_MIN, INT32_MIN};
  EXPECT_EQ(core::Rotate(ones, low), (Vec3Um{INT32_MIN, INT32_MAX, INT32_MIN}));
}

TEST(Rotation, MultiplyIsTheExactRoundedProduct) {
  std::mt19937_64 rng(0x22u);
  for (int n = 0; n < 100000; ++n) {
    const Mat3Q30 a = RandomRotation(rng);
    const Mat3Q30 b = RandomRotation(rng);
    const Mat3Q30 c = core::Multiply(a, b);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const i128 sum = i128{a.m[i][0]} * b.m[0][j] + i128{a.m[i][1]} * b.m[1][j] + i128{a.m[i][2]} * b.m[2][j];
        ASSERT_EQ(c.m[i][j], ExactRoundSat(sum));
      }
    }
  }
}

TEST(Rotation, RotateAgainstTrueRotation) {
  std::mt19937_64 rng(0x23u);
  double worst_um = 0;
  for (int n = 0; n < 100000; ++n) {
    const core::BinaryAngle a{static_cast<std::int32_t>(rng())};
    const core::BinaryAngle b{static_cast<std::int32_t>(rng())};
    const Mat3Q30 r = core::RotationZ(core::SinCos(a));
    const Mat3Q30 p = core::RotationPitchUp(core::SinCos(b));
    const Rot tr = TrueRotationZ(RadiansOf(a));
    const Rot tp = TruePitchUp(RadiansOf(b));
    // Site-scale vectors: up to ±100 m per component.
    const Vec3Um v{static_cast<std::int32_t>(rng() % 200000001) - 100000000,
                   static_cast<std::int32_t>(rng() % 200000001) - 100000000,
                   static_cast<std::int32_t>(rng() % 200000001) - 100000000};
    const double vd[3] = {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)};
    const double length = std::sqrt(vd[0] * vd[0] + vd[1] * vd[1] + vd[2] * vd[2]);
    const double bound = 0.5 + 3.0 * length * kSinCosMaxErrorLsb / kQ30;
    for (int which = 0; which < 2; ++which) {
      const Vec3Um out = core::Rotate(which == 0 ? r : p, v);
      double ref[3];
      Apply(which == 0 ? tr : tp, vd, ref);
      const double err = std::max({std::fabs(out.x - ref[0]), std::fabs(out.y - ref[1]), std::fabs(out.z - ref[2])});
      worst_um = std::max(worst_um, err);
      ASSERT_LE(err, bound) << "angle raw " << (which == 0 ? a.raw : b.raw);
    }
  }
  std::printf("Rotate vs true rotation, |v| <= 173 m: max component error %.3f um\n", worst_um);
}

TEST(Rotation, ComposeAgainstDoubleComposition) {
  std::mt19937_64 rng(0x24u);
  double worst_um = 0;
  for (int n = 0; n < 50000; ++n) {
    // A chain like the excavator's: swing, then three pitches, each with a
    // translation of up to 6 m.
    PoseUm pose = core::kIdentityPose;
    Rot rot{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    double t[3] = {0, 0, 0};
    for (int link = 0; link < 4; ++link) {
      const core::BinaryAngle a{static_cast<std::int32_t>(rng())};
      const Vec3Um off{static_cast<std::int32_t>(rng() % 12000001) - 6000000,
                       static_cast<std::int32_t>(rng() % 12000001) - 6000000,
                       static_cast<std::int32_t>(rng() % 12000001) - 6000000};
      const PoseUm child{link == 0 ? core::RotationZ(core::SinCos(a)) : core::RotationPitchUp(core::SinCos(a)), off};
      pose = core::Compose(pose, child);
      const double offd[3] = {static_cast<double>(off.x), static_cast<double>(off.y), static_cast<double>(off.z)};
      double moved[3];
      Apply(rot, offd, moved);
      for (int i = 0; i < 3; ++i) t[i] += moved[i];
      rot = Mul(rot, link == 0 ? TrueRotationZ(RadiansOf(a)) : TruePitchUp(RadiansOf(a)));
    }
    const Vec3Um local{static_cast<std::int32_t>(rng() % 4000001) - 2000000,
                       static_cast<std::int32_t>(rng() % 4000001) - 2000000,
                       static_cast<std::int32_t>(rng() % 4000001) - 2000000};
    const Vec3Um world = core::Apply(pose, local);
    const double ld[3] = {static_cast<double>(local.x), static_cast<double>(local.y), static_cast<double>(local.z)};
    double ref[3];
    Apply(rot, ld, ref);
    for (int i = 0; i < 3; ++i) ref[i] += t[i];
    const double err =
        std::max({std::fabs(world.x - ref[0]), std::fabs(world.y - ref[1]), std::fabs(world.z - ref[2])});
    worst_um = std::max(worst_um, err);
    ASSERT_LE(err, kComposeMaxErrorUm) << "case " << n;
  }
  std::printf("Compose of 4 links vs double: max component error %.3f um\n", worst_um);
}

TEST(Length, NormCeilUmIsTheCeilingOfTheNorm) {
  std::mt19937_64 rng(0x25u);
  for (int n = 0; n < 200000; ++n) {
    const unsigned shift = static_cast<unsigned>(rng() % 32);
    const Vec3Um v{static_cast<std::int32_t>(rng()) >> shift, static_cast<std::int32_t>(rng()) >> shift,
                   static_cast<std::int32_t>(rng()) >> shift};
    const std::uint64_t n2 = core::NormSquaredUm2(v);
    const i128 exact = i128{v.x} * v.x + i128{v.y} * v.y + i128{v.z} * v.z;
    ASSERT_EQ(static_cast<i128>(n2), exact);
    const std::uint64_t c = core::NormCeilUm(v);
    ASSERT_GE(static_cast<i128>(c) * c, exact);
    if (c > 0) {
      ASSERT_LT(static_cast<i128>(c - 1) * (c - 1), exact);
    }
  }
  // The largest vector: sqrt(3) * 2^31 = 3719550786.1 -> 3719550787.
  EXPECT_EQ(core::NormCeilUm(Vec3Um{INT32_MIN, INT32_MIN, INT32_MIN}), 3719550787u);
}

}  // namespace
