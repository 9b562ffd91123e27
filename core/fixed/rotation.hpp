// Rotations as 3x3 matrices of Q2.30 integers, and rigid poses.
//
// Rotating a micrometre vector widens each product to int64, sums the row
// (|sum| < 3 * 2^61, no overflow), then rounds half away from zero and
// saturates to int32. The rounding error is <= 0.5 µm per component plus the
// matrix entries' own error (SinCos: <= 1.01 LSB of Q30 each, so < 3e-9 of the
// vector's length per component; host_tests/core/fixed/rotation_test.cpp).
#pragma once

#include <cstdint>

#include "core/fixed/angle.hpp"
#include "core/fixed/fixed_math.hpp"
#include "core/fixed/length.hpp"

namespace core {

struct Mat3Q30 {
  std::int32_t m[3][3];

  friend constexpr bool operator==(const Mat3Q30&, const Mat3Q30&) = default;
};

inline constexpr Mat3Q30 kIdentityQ30 = {{{kQ30One, 0, 0}, {0, kQ30One, 0}, {0, 0, kQ30One}}};

constexpr Vec3Um Rotate(const Mat3Q30& r, const Vec3Um& v) {
  Vec3Um out{};
  std::int32_t* dst[3] = {&out.x, &out.y, &out.z};
  for (int i = 0; i < 3; ++i) {
    const std::int64_t sum =
        std::int64_t{r.m[i][0]} * v.x + std::int64_t{r.m[i][1]} * v.y + std::int64_t{r.m[i][2]} * v.z;
    *dst[i] = fx::SaturateToInt32(fx::RoundShiftRight(sum, kQ30Bits));
  }
  return out;
}

constexpr Mat3Q30 Multiply(const Mat3Q30& a, const Mat3Q30& b) {
  Mat3Q30 out;  // every entry written below: no zeroing on the cycle's path
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const std::int64_t sum = std::int64_t{a.m[i][0]} * b.m[0][j] + std::int64_t{a.m[i][1]} * b.m[1][j] +
                               std::int64_t{a.m[i][2]} * b.m[2][j];
      out.m[i][j] = fx::SaturateToInt32(fx::RoundShiftRight(sum, kQ30Bits));
    }
  }
  return out;
}

// Rotation about the world z axis (the swing axis: vertical).
constexpr Mat3Q30 RotationZ(const SinCosQ30& sc) {
  return {{{sc.cos_q30, -sc.sin_q30, 0}, {sc.sin_q30, sc.cos_q30, 0}, {0, 0, kQ30One}}};
}

// Rotation about the y axis with the excavator convention: a positive angle
// raises the x axis (pitch up), i.e. x -> (cos, 0, sin).
constexpr Mat3Q30 RotationPitchUp(const SinCosQ30& sc) {
  return {{{sc.cos_q30, 0, -sc.sin_q30}, {0, kQ30One, 0}, {sc.sin_q30, 0, sc.cos_q30}}};
}

// A rigid transform: world = rotation * local + translation.
struct PoseUm {
  Mat3Q30 rotation;
  Vec3Um translation_um;

  friend constexpr bool operator==(const PoseUm&, const PoseUm&) = default;
};

inline constexpr PoseUm kIdentityPose = {kIdentityQ30, {0, 0, 0}};

constexpr Vec3Um Apply(const PoseUm& pose, const Vec3Um& local_um) {
  return Add(Rotate(pose.rotation, local_um), pose.translation_um);
}

// parent * child: the child's frame expressed in the parent's parent.
constexpr PoseUm Compose(const PoseUm& parent, const PoseUm& child) {
  return {Multiply(parent.rotation, child.rotation), Apply(parent, child.translation_um)};
}

}  // namespace core
