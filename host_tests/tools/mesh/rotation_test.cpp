// tools::Rot3: the tools' one roll-pitch-yaw convention and its exact
// axis-aligned entries.
#include "tools/common/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace tools {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

// The convention written out step by step: roll about x, then pitch about
// y, then yaw about z.
Vec3 StepByStep(const Vec3& v, const Vec3& rpy) {
  const double cr = std::cos(rpy.x), sr = std::sin(rpy.x);
  const double cp = std::cos(rpy.y), sp = std::sin(rpy.y);
  const double cy = std::cos(rpy.z), sy = std::sin(rpy.z);
  const Vec3 a{v.x, cr * v.y - sr * v.z, sr * v.y + cr * v.z};
  const Vec3 b{cp * a.x + sp * a.z, a.y, -sp * a.x + cp * a.z};
  return {cy * b.x - sy * b.y, sy * b.x + cy * b.y, b.z};
}

TEST(Rot3Test, FromRpyIsRollThenPitchThenYaw) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> a(-std::numbers::pi, std::numbers::pi);
  for (int i = 0; i < 200; ++i) {
    const Vec3 rpy{a(rng), a(rng) / 2, a(rng)}, v{a(rng), a(rng), a(rng)};
    const Rot3 r = Rot3::FromRpy(rpy);
    EXPECT_NEAR(Norm(r.Apply(v) - StepByStep(v, rpy)), 0, 1e-12);
    EXPECT_NEAR(Norm(r.ApplyInverse(r.Apply(v)) - v), 0, 1e-12);
  }
}

TEST(Rot3Test, AxisAlignedAnglesGiveExactEntries) {
  // cos(pi / 2) is 6e-17 in doubles; the matrix has exact 0 and +-1.
  const Rot3 yaw = Rot3::FromRpy({0, 0, kHalfPi});
  const double want[3][3] = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(yaw.m[i][j], want[i][j]) << i << "," << j;
  const Vec3 y = yaw.Apply({1, 0, 0});
  EXPECT_EQ(y.x, 0.0);
  EXPECT_EQ(y.y, 1.0);
  EXPECT_EQ(y.z, 0.0);
  const Vec3 z = Rot3::FromRpy({kHalfPi, 0, 0}).Apply({0, 1, 0});  // roll: y -> z
  EXPECT_EQ(z.x, 0.0);
  EXPECT_EQ(z.y, 0.0);
  EXPECT_EQ(z.z, 1.0);
}

TEST(Rot3Test, FromZAxisTakesZOntoTheAxis) {
  for (const Vec3 axis : {Vec3{0, 0, 2}, Vec3{1, 0, 0}, Vec3{0.3, -0.4, 0.5}, Vec3{-1, 1e-3, 0}}) {
    const Rot3 r = Rot3::FromZAxis(axis);
    EXPECT_NEAR(Norm(r.Apply({0, 0, 1}) - Normalized(axis)), 0, 1e-15);
    EXPECT_NEAR(Dot(r.Apply({1, 0, 0}), r.Apply({0, 1, 0})), 0, 1e-15);
    EXPECT_NEAR(Norm(r.Apply({1, 0, 0})), 1, 1e-15);
  }
}

}  // namespace
}  // namespace tools
