// The one CGAL predicate the repair needs, in its own file: CGAL's headers
// are heavy, and only this translation unit pays for them.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "tools/site/mesh_repair.hpp"

namespace tools::site::detail {

bool ExactlyCollinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  using Point = CGAL::Epick::Point_3;
  return CGAL::collinear(Point(a.x, a.y, a.z), Point(b.x, b.y, b.z), Point(c.x, c.y, c.z));
}

}  // namespace tools::site::detail
