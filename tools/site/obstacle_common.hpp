// Helpers the obstacle kinds share (messages, posed bounds, the soil's top);
// not part of the site API.
#pragma once

#include <algorithm>
#include <limits>
#include <sstream>
#include <string>

#include "tools/site/geometry.hpp"
#include "tools/site/site.hpp"

namespace tools::site::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kPi = 3.14159265358979323846;

inline std::string Fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

inline std::string FmtVec(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

// ` "name"`, or nothing for an unnamed obstacle.
inline std::string Quoted(const std::string& name) { return name.empty() ? std::string() : " \"" + name + "\""; }

// World bounds of the local box lo..hi under the pose.
inline mesh::Aabb PosedBoxBounds(const Pose& pose, const Vec3& lo, const Vec3& hi) {
  mesh::Aabb b = geo::EmptyAabb();
  for (int i = 0; i < 8; ++i) {
    geo::Grow(b, pose.ToWorld({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}));
  }
  return b;
}

// Obstacle::CubeDistanceBelow for a kind whose solid is bounded by exactly
// bvh's triangles, grown by `grow` (0 but for meshes): -1 where Query finds
// the centre inside, else the cube's gap to the triangles less grow, within
// [0, cap]. A cube that reaches into the solid from a centre outside it
// crosses the boundary, so its gap to the triangles is 0 there.
inline double CubeGapToBoundary(const Obstacle& o, const geo::TriangleBvh& bvh, double grow, const Vec3& centre,
                                double half, double cap) {
  if (o.Query(centre, cap + half).distance_m <= 0) return -1;
  return std::clamp(bvh.CubeGapBelow(centre, half, cap + grow) - grow, 0.0, cap);
}

// The highest point of the initial soil surface.
inline double SoilMax(const Soil& soil) {
  if (soil.heights_m.empty()) return soil.surface_z_m;
  return *std::max_element(soil.heights_m.begin(), soil.heights_m.end());
}

}  // namespace tools::site::detail
