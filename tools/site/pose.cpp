#include "tools/site/pose.hpp"

namespace tools::site {

Pose Pose::FromRpy(const Vec3& rpy_rad, const Vec3& translation_m) {
  Pose p;
  p.rotation = Rot3::FromRpy(rpy_rad);
  p.translation_m = translation_m;
  return p;
}

Vec3 Pose::RotateToWorld(const Vec3& v) const { return rotation.Apply(v); }

Vec3 Pose::ToWorld(const Vec3& local) const { return RotateToWorld(local) + translation_m; }

Vec3 Pose::ToLocal(const Vec3& world) const { return rotation.ApplyInverse(world - translation_m); }

}  // namespace tools::site
