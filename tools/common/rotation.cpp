#include "tools/common/rotation.hpp"

#include <cmath>

namespace tools {
namespace {

// Exact zeros and ones for the axis-aligned cases: cos(pi / 2) is 6e-17,
// not 0, and would tilt an axis-aligned face by that much.
void SnapExactValues(Rot3& r) {
  for (auto& row : r.m) {
    for (double& v : row) {
      if (std::fabs(v) < 1e-15) v = 0;
      if (std::fabs(v - 1) < 1e-15) v = 1;
      if (std::fabs(v + 1) < 1e-15) v = -1;
    }
  }
}

}  // namespace

Rot3 Rot3::FromRpy(const Vec3& rpy) {
  const double cr = std::cos(rpy.x), sr = std::sin(rpy.x);
  const double cp = std::cos(rpy.y), sp = std::sin(rpy.y);
  const double cy = std::cos(rpy.z), sy = std::sin(rpy.z);
  Rot3 r;
  r.m[0][0] = cy * cp;
  r.m[0][1] = cy * sp * sr - sy * cr;
  r.m[0][2] = cy * sp * cr + sy * sr;
  r.m[1][0] = sy * cp;
  r.m[1][1] = sy * sp * sr + cy * cr;
  r.m[1][2] = sy * sp * cr - cy * sr;
  r.m[2][0] = -sp;
  r.m[2][1] = cp * sr;
  r.m[2][2] = cp * cr;
  SnapExactValues(r);
  return r;
}

Rot3 Rot3::FromZAxis(const Vec3& axis) {
  const Vec3 z = Normalized(axis);
  const Vec3 helper = std::fabs(z.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 x = Normalized(Cross(helper, z));
  const Vec3 y = Cross(z, x);
  Rot3 r;
  const Vec3 cols[3] = {x, y, z};
  for (int c = 0; c < 3; ++c) {
    r.m[0][c] = cols[c].x;
    r.m[1][c] = cols[c].y;
    r.m[2][c] = cols[c].z;
  }
  return r;
}

Vec3 Rot3::Apply(const Vec3& v) const {
  return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
          m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

Vec3 Rot3::ApplyInverse(const Vec3& v) const {
  return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z, m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
          m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
}

}  // namespace tools
