// A rigid pose of a site obstacle: world = rotation * local + translation.
#pragma once

#include "tools/common/rotation.hpp"
#include "tools/common/vec3.hpp"

namespace tools::site {

struct Pose {
  Rot3 rotation;  // columns: the obstacle's local axes in the world frame
  Vec3 translation_m;

  // Roll-pitch-yaw as tools::Rot3::FromRpy: R = Rz(yaw) * Ry(pitch) * Rx(roll).
  static Pose FromRpy(const Vec3& rpy_rad, const Vec3& translation_m);
  Vec3 ToWorld(const Vec3& local) const;
  Vec3 ToLocal(const Vec3& world) const;
  Vec3 RotateToWorld(const Vec3& v) const;
};

}  // namespace tools::site
