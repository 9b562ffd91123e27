#include "tools/machine/triangle_clip.hpp"

#include <cmath>
#include <utility>

namespace tools::machine {
namespace {

double Coord(const Vec3& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }
void SetCoord(Vec3& v, int axis, double value) { (axis == 0 ? v.x : axis == 1 ? v.y : v.z) = value; }

}  // namespace

bool TriBoxOverlap(const SurfaceTriangle& t, const Vec3& lo, const Vec3& hi) {
  constexpr double kEps = 1e-9;
  if (t.box.max.x < lo.x - kEps || t.box.min.x > hi.x + kEps || t.box.max.y < lo.y - kEps ||
      t.box.min.y > hi.y + kEps || t.box.max.z < lo.z - kEps || t.box.min.z > hi.z + kEps) {
    return false;
  }
  const Vec3 c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
  const double reach = e.x * std::fabs(t.n.x) + e.y * std::fabs(t.n.y) + e.z * std::fabs(t.n.z);
  return std::fabs(Dot(t.n, c - t.a)) <= reach + kEps * (std::fabs(t.n.x) + std::fabs(t.n.y) + std::fabs(t.n.z));
}

int ClipTriangleToBox(const SurfaceTriangle& t, const Vec3& lo, const Vec3& hi, Vec3* out) {
  constexpr double kEps = 1e-9;
  Vec3 buf_a[16], buf_b[16];
  Vec3* cur = buf_a;
  Vec3* next = buf_b;
  int n = 3;
  cur[0] = t.a;
  cur[1] = t.b;
  cur[2] = t.c;
  for (int axis = 0; axis < 3 && n > 0; ++axis) {
    for (int side = 0; side < 2 && n > 0; ++side) {
      const double bound = side == 0 ? Coord(lo, axis) - kEps : Coord(hi, axis) + kEps;
      auto inside = [&](const Vec3& p) { return side == 0 ? Coord(p, axis) >= bound : Coord(p, axis) <= bound; };
      int m = 0;
      for (int i = 0; i < n; ++i) {
        const Vec3& p = cur[i];
        const Vec3& q = cur[(i + 1) % n];
        const bool pin = inside(p), qin = inside(q);
        if (pin) next[m++] = p;
        if (pin != qin) {
          const double s = (bound - Coord(p, axis)) / (Coord(q, axis) - Coord(p, axis));
          Vec3 x = p + (q - p) * s;
          SetCoord(x, axis, bound);
          next[m++] = x;
        }
      }
      std::swap(cur, next);
      n = m;
    }
  }
  for (int i = 0; i < n; ++i) out[i] = cur[i];
  return n;
}

}  // namespace tools::machine
