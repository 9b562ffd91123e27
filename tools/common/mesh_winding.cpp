#include "tools/common/mesh_winding.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "tools/common/mesh_internal.hpp"

namespace tools::mesh {
namespace {

using detail::Axis;
using detail::EmptyBox;
using detail::Grow;

double MaxAbs(const Vec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

// +1 or -1 when x's sign is certain given |rounding error| <= bound, else 0.
int CertainSign(double x, double bound) { return x > bound ? 1 : (x < -bound ? -1 : 0); }

// A rounding-error bound for d . (a x b) with |d_i| <= 1, every product
// and sum rounded once (18 eps |a|max |b|max, doubled for margin); the same
// for the triple product a . (b x c).
constexpr double kTripleErr = 32 * std::numeric_limits<double>::epsilon();

// Generic ray directions: every component well away from 0 (for the slab
// test) and no simple ratios, so rays from grid points do not run along
// faces or through vertices of grid-aligned meshes.
constexpr Vec3 kRayDirs[] = {{0.5377, 0.8343, -0.1219},   {-0.6611, 0.2513, 0.7069}, {0.3149, -0.5839, 0.7483},
                             {-0.2297, -0.7341, -0.6389}, {0.7933, -0.1701, 0.5845}, {-0.4457, 0.6217, -0.6443},
                             {0.1361, 0.9173, 0.3742},    {-0.8707, -0.3567, 0.3383}};

}  // namespace

double WindingNumber(const std::vector<Triangle>& triangles, const Vec3& p) {
  // Van Oosterom & Strackee: the solid angle of each triangle seen from p.
  double total = 0;
  for (const Triangle& t : triangles) {
    const Vec3 a = t.a - p, b = t.b - p, c = t.c - p;
    const double la = Norm(a), lb = Norm(b), lc = Norm(c);
    const double num = Dot(a, Cross(b, c));
    const double den = la * lb * lc + Dot(a, b) * lc + Dot(b, c) * la + Dot(c, a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * std::numbers::pi);
}

double WindingNumber(const Mesh& mesh, const Vec3& p) { return WindingNumber(mesh.triangles, p); }

bool PointInsideClosedMesh(const Mesh& mesh, const Vec3& p) { return std::fabs(WindingNumber(mesh, p)) >= 0.5; }

WindingQuery::WindingQuery(std::vector<Triangle> triangles) : triangles_(std::move(triangles)) {
  if (triangles_.empty()) return;
  std::vector<Vec3> centroids(triangles_.size());
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    const Triangle& t = triangles_[i];
    centroids[i] = (t.a + t.b + t.c) * (1.0 / 3.0);
  }
  nodes_.reserve(triangles_.size());
  Build(0, static_cast<std::uint32_t>(triangles_.size()), centroids);
}

std::uint32_t WindingQuery::Build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  Aabb box = EmptyBox(), cbox = EmptyBox();
  for (std::uint32_t i = begin; i < end; ++i) {
    Grow(box, triangles_[i].a);
    Grow(box, triangles_[i].b);
    Grow(box, triangles_[i].c);
    Grow(cbox, centroids[i]);
  }
  // Far above the slab test's rounding, far below any geometry that matters.
  const double margin = 1e-9 * (1 + std::max(MaxAbs(box.min), MaxAbs(box.max)));
  nodes_[index].box = {box.min - Vec3{margin, margin, margin}, box.max + Vec3{margin, margin, margin}};
  constexpr std::uint32_t kLeafSize = 4;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  const Vec3 ext = cbox.max - cbox.min;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::vector<std::uint32_t> order(end - begin);
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = begin + i;
  std::nth_element(order.begin(), order.begin() + (mid - begin), order.end(), [&](std::uint32_t l, std::uint32_t r) {
    return Axis(centroids[l], axis) < Axis(centroids[r], axis);
  });
  std::vector<Triangle> tris(order.size());
  std::vector<Vec3> cents(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    tris[i] = triangles_[order[i]];
    cents[i] = centroids[order[i]];
  }
  std::copy(tris.begin(), tris.end(), triangles_.begin() + begin);
  std::copy(cents.begin(), cents.end(), centroids.begin() + begin);
  Build(begin, mid, centroids);
  nodes_[index].first = Build(mid, end, centroids);
  nodes_[index].count = 0;
  return index;
}

bool WindingQuery::CastRay(const Vec3& p, const Vec3& dir, int& winding) const {
  // The line p + s dir crosses triangle abc iff the three edge functions
  // dir . (A x B) (A = a - p, ...) share one sign sigma; the crossing is on
  // the ray (s > 0) iff the tetrahedron volume A . (B x C) has that sign
  // too, and it leaves an outward face (+1) or enters one (-1) as sigma
  // says. For a closed mesh the sum is the winding number at p.
  winding = 0;
  const double inv[3] = {1 / dir.x, 1 / dir.y, 1 / dir.z};
  const double pc[3] = {p.x, p.y, p.z};
  const double slack = 1e-9 * (1 + MaxAbs(p));
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const double lo[3] = {node.box.min.x, node.box.min.y, node.box.min.z};
    const double hi[3] = {node.box.max.x, node.box.max.y, node.box.max.z};
    double s0 = 0, s1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      double ta = (lo[a] - pc[a]) * inv[a], tb = (hi[a] - pc[a]) * inv[a];
      if (ta > tb) std::swap(ta, tb);
      s0 = std::max(s0, ta);
      s1 = std::min(s1, tb);
    }
    if (s0 > s1 + slack) continue;
    if (node.count == 0) {
      if (top + 2 > 128) return false;  // depth is ~log2(n); never reached
      stack[top++] = node.first;
      stack[top++] = static_cast<std::uint32_t>(&node - nodes_.data()) + 1;
      continue;
    }
    for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
      const Triangle& t = triangles_[i];
      const Vec3 a = t.a - p, b = t.b - p, c = t.c - p;
      const double ma = MaxAbs(a), mb = MaxAbs(b), mc = MaxAbs(c);
      const int s_ab = CertainSign(Dot(dir, Cross(a, b)), kTripleErr * ma * mb);
      const int s_bc = CertainSign(Dot(dir, Cross(b, c)), kTripleErr * mb * mc);
      const int s_ca = CertainSign(Dot(dir, Cross(c, a)), kTripleErr * mc * ma);
      // Two certain, opposite signs: the line misses, whatever the third.
      if (s_ab * s_bc < 0 || s_bc * s_ca < 0 || s_ca * s_ab < 0) continue;
      if (s_ab == 0 || s_bc == 0 || s_ca == 0) return false;  // too near an edge or vertex
      const int side = CertainSign(Dot(a, Cross(b, c)), kTripleErr * ma * mb * mc);
      if (side == 0) return false;  // p (nearly) on this triangle
      if (side == s_ab) winding += s_ab;
    }
  }
  return true;
}

double WindingQuery::Winding(const Vec3& p) const {
  if (triangles_.empty()) return 0;
  for (const Vec3& dir : kRayDirs) {
    int w = 0;
    if (CastRay(p, dir, w)) return w;
  }
  // Every ray grazed an edge or p lies on the surface: sum solid angles.
  return WindingNumber(triangles_, p);
}

bool WindingQuery::Inside(const Vec3& p) const { return std::fabs(Winding(p)) >= 0.5; }

}  // namespace tools::mesh
