#include "tools/common/mesh_query.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tools/common/mesh_geometry.hpp"
#include "tools/common/mesh_internal.hpp"

namespace tools::mesh {
namespace {

using detail::Axis;
using detail::ClosestWithFeature;
using detail::EmptyBox;
using detail::Grow;
using detail::kFace;

double BoxDistance2(const Aabb& b, const Vec3& p) {
  const double dx = std::max({b.min.x - p.x, 0.0, p.x - b.max.x});
  const double dy = std::max({b.min.y - p.y, 0.0, p.y - b.max.y});
  const double dz = std::max({b.min.z - p.z, 0.0, p.z - b.max.z});
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

MeshQuery::MeshQuery(const Mesh& mesh) : triangles_(mesh.triangles), winding_(mesh.triangles) {
  const std::size_t n = triangles_.size();
  bounds_ = Bounds(mesh);
  if (n == 0) return;

  order_.resize(n);
  std::vector<Vec3> centroids(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    order_[i] = i;
    const Triangle& t = triangles_[i];
    centroids[i] = (t.a + t.b + t.c) * (1.0 / 3.0);
  }
  nodes_.reserve(2 * n / 2 + 1);
  Build(0, static_cast<std::uint32_t>(n), centroids);
}

std::uint32_t MeshQuery::Build(std::uint32_t first, std::uint32_t count, std::vector<Vec3>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  Aabb box = EmptyBox();
  Aabb cbox = EmptyBox();
  for (std::uint32_t i = first; i < first + count; ++i) {
    const Triangle& t = triangles_[order_[i]];
    Grow(box, t.a);
    Grow(box, t.b);
    Grow(box, t.c);
    Grow(cbox, centroids[order_[i]]);
  }
  nodes_[index].box = box;
  constexpr std::uint32_t kLeafSize = 4;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  const Vec3 ext = cbox.max - cbox.min;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
  const std::uint32_t half = count / 2;
  std::nth_element(
      order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
      [&](std::uint32_t a, std::uint32_t b) { return Axis(centroids[a], axis) < Axis(centroids[b], axis); });
  const std::uint32_t left = Build(first, half, centroids);
  const std::uint32_t right = Build(first + half, count - half, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

MeshQuery::Hit MeshQuery::Closest(const Vec3& p) const {
  Hit best{std::numeric_limits<double>::infinity(), 0, kFace, {}};
  if (nodes_.empty()) return best;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (BoxDistance2(node.box, p) >= best.d2) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        int feature = kFace;
        const Vec3 q = ClosestWithFeature(p, triangles_[order_[i]], feature);
        const double d2 = Dot(p - q, p - q);
        if (d2 < best.d2) best = {d2, order_[i], feature, q};
      }
      continue;
    }
    // Nearer child last, so it is popped first.
    const double dl = BoxDistance2(nodes_[node.left].box, p);
    const double dr = BoxDistance2(nodes_[node.right].box, p);
    if (top + 2 > 128) continue;  // depth is ~2 log2(n); never reached
    if (dl < dr) {
      stack[top++] = node.right;
      stack[top++] = node.left;
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return best;
}

double MeshQuery::SurfaceDistance(const Vec3& p) const { return std::sqrt(Closest(p).d2); }

double MeshQuery::SignedDistance(const Vec3& p) const {
  const Hit h = Closest(p);
  if (!std::isfinite(h.d2)) return std::numeric_limits<double>::infinity();
  const double d = std::sqrt(h.d2);
  if (d == 0) return 0;
  return winding_.Inside(p) ? -d : d;
}

double MeshQuery::SolidDistance(const Vec3& p) const { return std::max(0.0, SignedDistance(p)); }

bool MeshQuery::Inside(const Vec3& p) const { return SignedDistance(p) <= 0; }

}  // namespace tools::mesh
