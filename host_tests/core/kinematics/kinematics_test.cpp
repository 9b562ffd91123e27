// FK and IK of the excavator in fixed point against a double reference, over
// the whole joint range; cylindrical <-> Cartesian conversions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/kinematics/excavator_kinematics.hpp"
#include "test_tables.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTurn = 4294967296.0;

double Rad(core::BinaryAngle a) { return a.raw / kTurn * 2 * kPi; }
core::BinaryAngle FromRad(double r) {
  return {static_cast<std::int32_t>(
      static_cast<std::int64_t>(std::llround(std::remainder(r, 2 * kPi) / (2 * kPi) * kTurn)))};
}

struct RefPoint {
  double x, y, z;
};

// Double-precision reference of the chain in excavator_params.hpp.
RefPoint RefTeeth(const core::ExcavatorParams& p, const core::JointAngles& q) {
  const double psi = Rad(p.base_heading) + Rad(q.q[0]);
  const double t1 = Rad(q.q[1]), t12 = t1 + Rad(q.q[2]), t123 = t12 + Rad(q.q[3]);
  const double r = p.boom_foot_x_um * 1e-6 + p.boom_length_um * 1e-6 * std::cos(t1) +
                   p.stick_length_um * 1e-6 * std::cos(t12) + p.bucket_length_um * 1e-6 * std::cos(t123);
  const double z = p.swing_height_um * 1e-6 + p.boom_foot_z_um * 1e-6 + p.boom_length_um * 1e-6 * std::sin(t1) +
                   p.stick_length_um * 1e-6 * std::sin(t12) + p.bucket_length_um * 1e-6 * std::sin(t123);
  return {p.base_position_um.x * 1e-6 + r * std::cos(psi), p.base_position_um.y * 1e-6 + r * std::sin(psi),
          p.base_position_um.z * 1e-6 + z};
}

core::JointAngles RandomJoints(const core::ExcavatorParams& p, std::mt19937_64& rng) {
  core::JointAngles q{};
  for (int j = 0; j < 4; ++j) {
    std::uniform_int_distribution<std::int64_t> d(p.joint_min[j].raw, p.joint_max[j].raw);
    q.q[j] = {static_cast<std::int32_t>(d(rng))};
  }
  return q;
}

core::ExcavatorParams PlacedParams() {
  core::ExcavatorParams p = test_support::TestExcavatorParams();
  p.base_position_um = {1234567, -2345678, 345678};
  p.base_heading = FromRad(0.7);
  return p;
}

TEST(ForwardKinematics, TeethMatchDoubleReferenceOverJointRange) {
  const core::ExcavatorParams p = PlacedParams();
  std::mt19937_64 rng(11);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const core::JointAngles q = RandomJoints(p, rng);
    const core::ExcavatorPoses fk = core::ForwardKinematics(p, q);
    const RefPoint ref = RefTeeth(p, q);
    worst = std::max({worst, std::abs(fk.teeth_um.x * 1e-6 - ref.x), std::abs(fk.teeth_um.y * 1e-6 - ref.y),
                      std::abs(fk.teeth_um.z * 1e-6 - ref.z)});
  }
  // Documented bound: a few µm (Q30 rotations rounded at each of 5 joints).
  EXPECT_LT(worst, 8e-6) << "worst FK error " << worst * 1e6 << " µm";
}

TEST(ForwardKinematics, AttitudeIsSumOfPitchJoints) {
  const core::ExcavatorParams p = PlacedParams();
  core::JointAngles q{};
  q.q[1] = core::AngleFromMillidegrees(30000);
  q.q[2] = core::AngleFromMillidegrees(-100000);
  q.q[3] = core::AngleFromMillidegrees(-20000);
  const auto fk = core::ForwardKinematics(p, q);
  EXPECT_EQ(fk.attitude.raw, core::AddWrap(core::AddWrap(q.q[1], q.q[2]), q.q[3]).raw);
  // The bucket frame's x axis points along φ in the arm plane.
  const double phi = Rad(fk.attitude);
  EXPECT_NEAR(fk.link[core::kLinkBucket].rotation.m[2][0] / 1073741824.0, std::sin(phi), 1e-8);
}

TEST(InverseKinematics, RoundTripsForwardKinematicsOverJointRange) {
  const core::ExcavatorParams p = PlacedParams();
  std::mt19937_64 rng(12);
  int checked = 0;
  std::int64_t worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const core::JointAngles q = RandomJoints(p, rng);
    // Away from the stretched-out singularity, where IK is ill-conditioned.
    if (std::abs(std::cos(Rad(q.q[2]))) > 0.999) continue;
    const auto fk = core::ForwardKinematics(p, q);
    core::JointAngles hint = q;
    // Swing comes from the point itself; the hint stays 5° away inside the
    // range (this range stops 0.01° short of a whole turn, and IK steps from
    // the hint without crossing that gap).
    hint.q[0] = core::AddWrap(q.q[0], core::AngleFromMillidegrees(q.q[0].raw > 0 ? -5000 : 5000));
    const core::IkResult ik = core::InverseKinematics(p, fk.teeth_um, fk.attitude, hint);
    ASSERT_NE(ik.status, core::IkStatus::kUnreachable) << "i=" << i;
    for (int j = 0; j < 4; ++j) worst = std::max<std::int64_t>(worst, std::abs(core::SubWrap(ik.q.q[j], q.q[j]).raw));
    // And the teeth land where they were.
    const auto back = core::ForwardKinematics(p, ik.q);
    EXPECT_LE(std::abs(back.teeth_um.x - fk.teeth_um.x), 30) << i;
    EXPECT_LE(std::abs(back.teeth_um.z - fk.teeth_um.z), 30) << i;
    ++checked;
  }
  EXPECT_GT(checked, 15000);
  // Documented bound: 2^-20 turn.
  EXPECT_LE(worst, std::int64_t{1} << 12) << "worst joint error " << worst << " counts";
}

TEST(InverseKinematics, UnreachablePointsAreReported) {
  const core::ExcavatorParams p = test_support::TestExcavatorParams();
  core::JointAngles hint{};
  const core::IkResult far = core::InverseKinematics(p, {20000000, 0, 0}, {0}, hint);
  EXPECT_EQ(far.status, core::IkStatus::kUnreachable);
  const core::IkResult extreme = core::InverseKinematics(p, {2147483647, -2147483647, 0}, {0}, hint);
  EXPECT_EQ(extreme.status, core::IkStatus::kUnreachable);
}

TEST(InverseKinematics, ClipsAtJointLimitsAndSaysSo) {
  const core::ExcavatorParams p = test_support::TestExcavatorParams();
  core::JointAngles q{};
  q.q[1] = core::AngleFromMillidegrees(20000);
  q.q[2] = core::AngleFromMillidegrees(-90000);
  q.q[3] = core::AngleFromMillidegrees(-60000);
  const auto fk = core::ForwardKinematics(p, q);
  // Ask for an attitude whose bucket joint would be far past its limit.
  const core::BinaryAngle wild = core::AddWrap(fk.attitude, core::AngleFromMillidegrees(150000));
  const core::IkResult ik = core::InverseKinematics(p, fk.teeth_um, wild, q);
  EXPECT_EQ(ik.status, core::IkStatus::kClipped);
  for (int j = 0; j < 4; ++j) {
    EXPECT_GE(ik.q.q[j].raw, p.joint_min[j].raw);
    EXPECT_LE(ik.q.q[j].raw, p.joint_max[j].raw);
  }
}

TEST(Cylindrical, CartesianConversionMatchesReference) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_int_distribution<std::int32_t> inc(-20000, 20000);
  for (int i = 0; i < 10000; ++i) {
    const double h = ang(rng);
    const std::int32_t dr = inc(rng), dt = inc(rng), dz = inc(rng);
    const core::Vec3Um v = core::CylindricalToCartesian(FromRad(h), dr, dt, dz);
    EXPECT_NEAR(v.x, dr * std::cos(h) - dt * std::sin(h), 1.01);
    EXPECT_NEAR(v.y, dr * std::sin(h) + dt * std::cos(h), 1.01);
    EXPECT_EQ(v.z, dz);
  }
}

TEST(Cylindrical, ToCylindricalRoundTrips) {
  const core::ExcavatorParams p = PlacedParams();
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> ang(-kPi, kPi), rad(0.5, 10), hz(-6, 8);
  for (int i = 0; i < 10000; ++i) {
    const double h = ang(rng), r = rad(rng), z = hz(rng);
    const core::Vec3Um w{static_cast<std::int32_t>(std::lround(p.base_position_um.x + r * 1e6 * std::cos(h))),
                         static_cast<std::int32_t>(std::lround(p.base_position_um.y + r * 1e6 * std::sin(h))),
                         static_cast<std::int32_t>(std::lround(p.base_position_um.z + z * 1e6))};
    const core::CylindricalUm c = core::ToCylindrical(p, w);
    EXPECT_NEAR(c.radius_um, r * 1e6, 1.5);
    // The point itself is rounded to 1 µm: that alone turns it by up to 1 µm / r.
    EXPECT_NEAR(std::remainder(Rad(c.heading) - h, 2 * kPi), 0, 1e-6 / r + 5e-8);
    EXPECT_NEAR(c.height_um, z * 1e6, 1.0);
  }
}

}  // namespace
