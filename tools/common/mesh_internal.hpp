// Helpers the mesh sources share; not part of the mesh API.
#pragma once

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "tools/common/mesh_types.hpp"

namespace tools::mesh::detail {

inline std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

inline std::string FormatPoint(const Vec3& v) {
  // Appended, not chained operator+: gcc 12's -Wrestrict misfires on the
  // inlined temporaries of the chained form in optimised builds.
  std::string s = "(";
  s += Fmt(v.x);
  s += ", ";
  s += Fmt(v.y);
  s += ", ";
  s += Fmt(v.z);
  s += ")";
  return s;
}

inline void Grow(Aabb& box, const Vec3& v) {
  box.min = {std::min(box.min.x, v.x), std::min(box.min.y, v.y), std::min(box.min.z, v.z)};
  box.max = {std::max(box.max.x, v.x), std::max(box.max.y, v.y), std::max(box.max.z, v.z)};
}

inline Aabb EmptyBox() {
  const double inf = std::numeric_limits<double>::infinity();
  return {{inf, inf, inf}, {-inf, -inf, -inf}};
}

inline double Axis(const Vec3& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

// Where on a triangle its closest point lies.
enum Feature : int { kVertA = 0, kVertB, kVertC, kEdgeAb, kEdgeBc, kEdgeCa, kFace };

// Closest point of the triangle to p, with the Voronoi region (Feature) it
// lies in (mesh_geometry.cpp).
Vec3 ClosestWithFeature(const Vec3& p, const Triangle& tri, int& feature);

}  // namespace tools::mesh::detail
