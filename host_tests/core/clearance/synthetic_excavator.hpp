// A synthetic excavator for the clearance sweeps: rows of spheres like the
// firmware's paper model, and the kinematic chain computed by the test
// itself, in double precision from the joint angles (its own chain, not
// core::ForwardKinematics).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/kinematics/excavator_params.hpp"
#include "core/model/sphere_model.hpp"

namespace synthetic_excavator {

struct DPose {
  double r[3][3];
  double t[3];
};

inline DPose Mul(const DPose& a, const DPose& b) {
  DPose o{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) o.r[i][j] = a.r[i][0] * b.r[0][j] + a.r[i][1] * b.r[1][j] + a.r[i][2] * b.r[2][j];
    o.t[i] = a.r[i][0] * b.t[0] + a.r[i][1] * b.t[1] + a.r[i][2] * b.t[2] + a.t[i];
  }
  return o;
}
inline DPose Trans(double x, double y, double z) { return {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {x, y, z}}; }
inline DPose Yaw(double a) {
  return {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}, {0, 0, 0}};
}
inline DPose Pitch(double a) {  // x -> (cos, 0, sin): pitch up
  return {{{std::cos(a), 0, -std::sin(a)}, {0, 1, 0}, {std::sin(a), 0, std::cos(a)}}, {0, 0, 0}};
}
inline double Rad(core::BinaryAngle a) { return a.raw / 4294967296.0 * 2 * 3.14159265358979323846; }

// The chain of core/kinematics/excavator_params.hpp, in µm and radians.
inline std::vector<DPose> RefPoses(const core::ExcavatorParams& p, const core::JointAngles& q) {
  const DPose base =
      Mul(Trans(p.base_position_um.x, p.base_position_um.y, p.base_position_um.z), Yaw(Rad(p.base_heading)));
  const DPose house = Mul(Mul(base, Trans(0, 0, p.swing_height_um)), Yaw(Rad(q.q[0])));
  const DPose boom = Mul(Mul(house, Trans(p.boom_foot_x_um, 0, p.boom_foot_z_um)), Pitch(Rad(q.q[1])));
  const DPose stick = Mul(Mul(boom, Trans(p.boom_length_um, 0, 0)), Pitch(Rad(q.q[2])));
  const DPose bucket = Mul(Mul(stick, Trans(p.stick_length_um, 0, 0)), Pitch(Rad(q.q[3])));
  return {base, house, boom, stick, bucket};
}

struct Synthetic {
  std::vector<core::SphereUm> spheres[core::kExcavatorLinkCount];
  core::ManipulatorModel model{};
};

// Rows of spheres like the firmware's paper model: tracks and house low and
// wide, the arm along its links, a bucket box at the stick tip.
inline Synthetic MakeSynthetic(std::mt19937_64& rng) {
  Synthetic s;
  std::uniform_int_distribution<std::int32_t> r(150000, 450000);
  auto row = [&](std::vector<core::SphereUm>& out, int n, double x0, double x1, double y, double z) {
    for (int i = 0; i < n; ++i) {
      const double x = x0 + (x1 - x0) * i / (n > 1 ? n - 1 : 1);
      out.push_back(
          {{static_cast<std::int32_t>(x), static_cast<std::int32_t>(y), static_cast<std::int32_t>(z)}, r(rng)});
    }
  };
  for (double y : {-1200000.0, 1200000.0}) row(s.spheres[core::kLinkTracks], 24, -2000000, 2000000, y, 450000);
  for (double y : {-900000.0, 0.0, 900000.0}) row(s.spheres[core::kLinkHouse], 16, -1500000, 1300000, y, 400000);
  row(s.spheres[core::kLinkHouse], 12, 0, 900000, 800000, 1400000);  // the cab
  row(s.spheres[core::kLinkBoom], 30, 0, 5700000, 0, 0);
  row(s.spheres[core::kLinkStick], 20, 0, 2900000, 0, 0);
  for (double y : {-450000.0, 0.0, 450000.0}) row(s.spheres[core::kLinkBucket], 10, 100000, 1400000, y, -200000);
  s.model.link_count = core::kExcavatorLinkCount;
  for (std::uint32_t l = 0; l < core::kExcavatorLinkCount; ++l) {
    s.model.links[l] = {s.spheres[l].data(), static_cast<std::uint32_t>(s.spheres[l].size()), core::LinkMode::kSticky};
  }
  return s;
}

// A posed sphere centre, in double.
inline void PoseCentre(const DPose& pose, const core::Vec3Um& c, double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = pose.r[i][0] * c.x + pose.r[i][1] * c.y + pose.r[i][2] * c.z + pose.t[i];
}

}  // namespace synthetic_excavator
