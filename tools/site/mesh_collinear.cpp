// The one CGAL predicate the repair needs, in its own file: CGAL's headers
// are heavy, and only this translation unit pays for them.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tools/site/mesh_repair.hpp"

namespace tools::site::detail {

bool ExactlyCollinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  // A cross product well above its rounding error is not zero: most
  // triangles are decided here, without CGAL's call (slow unoptimised).
  const Vec3 u = b - a, v = c - a;
  const Vec3 n = Cross(u, v);
  const double mu = std::max({std::fabs(u.x), std::fabs(u.y), std::fabs(u.z)});
  const double mv = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  const double bound = 16 * std::numeric_limits<double>::epsilon() * mu * mv;
  if (std::max({std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)}) > bound) return false;
  using Point = CGAL::Epick::Point_3;
  return CGAL::collinear(Point(a.x, a.y, a.z), Point(b.x, b.y, b.z), Point(c.x, c.y, c.z));
}

}  // namespace tools::site::detail
