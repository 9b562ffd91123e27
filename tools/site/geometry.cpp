#include "tools/site/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace tools::site::geo {

mesh::Aabb EmptyAabb() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
}

void Grow(mesh::Aabb& box, const Vec3& p) {
  box.min = {std::min(box.min.x, p.x), std::min(box.min.y, p.y), std::min(box.min.z, p.z)};
  box.max = {std::max(box.max.x, p.x), std::max(box.max.y, p.y), std::max(box.max.z, p.z)};
}

void Grow(mesh::Aabb& box, const mesh::Aabb& other) {
  if (IsEmpty(other)) return;
  Grow(box, other.min);
  Grow(box, other.max);
}

bool IsEmpty(const mesh::Aabb& box) { return !(box.min.x <= box.max.x); }

double AabbDistanceSq(const mesh::Aabb& box, const Vec3& p) {
  const double dx = std::max({box.min.x - p.x, 0.0, p.x - box.max.x});
  const double dy = std::max({box.min.y - p.y, 0.0, p.y - box.max.y});
  const double dz = std::max({box.min.z - p.z, 0.0, p.z - box.max.z});
  return dx * dx + dy * dy + dz * dz;
}

BoxProbe ProbeCentredBox(const Vec3& p, const Vec3& half) {
  const double qx = std::fabs(p.x) - half.x;
  const double qy = std::fabs(p.y) - half.y;
  const double qz = std::fabs(p.z) - half.z;
  const double ox = std::max(qx, 0.0), oy = std::max(qy, 0.0), oz = std::max(qz, 0.0);
  BoxProbe r;
  r.distance = std::sqrt(ox * ox + oy * oy + oz * oz);
  r.depth = std::max(0.0, -Max3(qx, qy, qz));
  return r;
}

double CubeToBoxGap(const Rot3& rotation, const Vec3& local_centre, const Vec3& box_half, double cube_half) {
  const double l[3] = {local_centre.x, local_centre.y, local_centre.z};
  const double h[3] = {box_half.x, box_half.y, box_half.z};
  double bounding_sq = 0, nearest_sq = 0;
  double off[3];  // local_centre minus its nearest point of the box
  for (int a = 0; a < 3; ++a) {
    // The cube's half extent along local axis a: the world axes' components.
    const double reach =
        cube_half * (std::fabs(rotation.m[0][a]) + std::fabs(rotation.m[1][a]) + std::fabs(rotation.m[2][a]));
    const double gap = std::max(std::fabs(l[a]) - h[a] - reach, 0.0);
    bounding_sq += gap * gap;
    off[a] = l[a] - std::clamp(l[a], -h[a], h[a]);
    nearest_sq += off[a] * off[a];
  }
  if (nearest_sq <= 0) return -1;
  const double across_plane = GapAcrossSupportPlane(rotation, Vec3{off[0], off[1], off[2]}, cube_half);
  return std::max({std::sqrt(bounding_sq), across_plane, 0.0});
}

double GapAcrossSupportPlane(const Rot3& rotation, const Vec3& offset, double cube_half) {
  const double d = Norm(offset);
  const Vec3 normal = rotation.Apply(offset * (1 / d));
  return d - cube_half * (std::fabs(normal.x) + std::fabs(normal.y) + std::fabs(normal.z));
}

namespace {

Vec3 ClosestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len_sq = Dot(ab, ab);
  if (len_sq <= 0) return a;
  const double t = std::clamp(Dot(p - a, ab) / len_sq, 0.0, 1.0);
  return a + t * ab;
}

double DistSq(const Vec3& a, const Vec3& b) {
  const Vec3 d = a - b;
  return Dot(d, d);
}

// Distance between the world-aligned cube centre ± half and the box (0 when
// they overlap).
double CubeAabbGap(const mesh::Aabb& box, const Vec3& c, double half) {
  const double dx = std::max({box.min.x - (c.x + half), 0.0, (c.x - half) - box.max.x});
  const double dy = std::max({box.min.y - (c.y + half), 0.0, (c.y - half) - box.max.y});
  const double dz = std::max({box.min.z - (c.z + half), 0.0, (c.z - half) - box.max.z});
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The gap between the projections of the cube centre ± half and of t onto
// the direction of v (not zero): a lower bound on their distance whatever v
// is, since both are projected, so a rounded normal costs tightness only.
double GapAlong(const Vec3& v, const Vec3& centre, double half, const mesh::Triangle& t) {
  const Vec3 u = v * (1 / Norm(v));
  const double c = Dot(u, centre), r = half * (std::fabs(u.x) + std::fabs(u.y) + std::fabs(u.z));
  const double lo = Min3(Dot(u, t.a), Dot(u, t.b), Dot(u, t.c));
  const double hi = Max3(Dot(u, t.a), Dot(u, t.b), Dot(u, t.c));
  return std::max(lo - (c + r), (c - r) - hi);
}

}  // namespace

ClosestPoint ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const Vec3 n = Cross(ab, ac);
  const double scale = std::max(Dot(ab, ab), Dot(ac, ac));
  if (!(Dot(n, n) > 1e-24 * scale * scale)) {
    // Degenerate (a sliver or a point): the closest point is on an edge.
    const Vec3 c1 = ClosestOnSegment(p, a, b), c2 = ClosestOnSegment(p, b, c), c3 = ClosestOnSegment(p, c, a);
    const double d1 = DistSq(p, c1), d2 = DistSq(p, c2), d3 = DistSq(p, c3);
    if (d1 <= d2 && d1 <= d3) return {c1, Feature::kEdgeAB};
    if (d2 <= d3) return {c2, Feature::kEdgeBC};
    return {c3, Feature::kEdgeCA};
  }
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {a, Feature::kVertexA};
  const Vec3 bp = p - b;
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {b, Feature::kVertexB};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, Feature::kEdgeAB};
  }
  const Vec3 cp = p - c;
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {c, Feature::kVertexC};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, Feature::kEdgeCA};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), Feature::kEdgeBC};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {a + ab * v + ac * w, Feature::kFace};
}

double CubeTriangleGapBelow(const Vec3& centre, double half, const mesh::Triangle& t) {
  mesh::Aabb box = EmptyAabb();
  Grow(box, t.a);
  Grow(box, t.b);
  Grow(box, t.c);
  double gap = CubeAabbGap(box, centre, half);
  const Vec3 n = Cross(t.b - t.a, t.c - t.a);
  if (Dot(n, n) > 0) gap = std::max(gap, GapAlong(n, centre, half, t));
  const Vec3 offset = centre - ClosestPointOnTriangle(centre, t.a, t.b, t.c).point;
  if (Dot(offset, offset) > 0) gap = std::max(gap, GapAlong(offset, centre, half, t));
  return std::max(gap, 0.0);
}

// ---------------------------------------------------------------- BVH

TriangleBvh::TriangleBvh(std::vector<mesh::Triangle> triangles) : triangles_(std::move(triangles)) {
  if (triangles_.empty()) return;
  std::vector<Vec3> centroids(triangles_.size());
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    const auto& t = triangles_[i];
    centroids[i] = (t.a + t.b + t.c) * (1.0 / 3.0);
  }
  nodes_.reserve(triangles_.size());  // about n/2 nodes for leaves of up to 4
  Build(0, static_cast<std::uint32_t>(triangles_.size()), centroids);
}

std::uint32_t TriangleBvh::Build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3>& centroids) {
  const std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  mesh::Aabb box = EmptyAabb(), cbox = EmptyAabb();
  for (std::uint32_t i = begin; i < end; ++i) {
    Grow(box, triangles_[i].a);
    Grow(box, triangles_[i].b);
    Grow(box, triangles_[i].c);
    Grow(cbox, centroids[i]);
  }
  nodes_[index].box = box;
  constexpr std::uint32_t kLeafSize = 4;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  const Vec3 size = cbox.max - cbox.min;
  const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
  auto key = [axis](const Vec3& v) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); };
  const std::uint32_t mid = begin + (end - begin) / 2;
  // Sort triangles and centroids together through an index permutation.
  std::vector<std::uint32_t> order(end - begin);
  std::iota(order.begin(), order.end(), begin);
  std::nth_element(order.begin(), order.begin() + (mid - begin), order.end(),
                   [&](std::uint32_t l, std::uint32_t r) { return key(centroids[l]) < key(centroids[r]); });
  std::vector<mesh::Triangle> tris(end - begin);
  std::vector<Vec3> cents(end - begin);
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    tris[i] = triangles_[order[i]];
    cents[i] = centroids[order[i]];
  }
  std::copy(tris.begin(), tris.end(), triangles_.begin() + begin);
  std::copy(cents.begin(), cents.end(), centroids.begin() + begin);
  Build(begin, mid, centroids);
  const std::uint32_t right = Build(mid, end, centroids);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

// Visits the leaves nearest first by box_gap (a lower bound on what any
// triangle inside a box can give), skipping every box whose gap is not below
// bound, which leaf may lower. Depth is O(log n) for a median split, far
// below the stack size.
template <typename BoxGap, typename Leaf>
void TriangleBvh::Walk(const double& bound, BoxGap box_gap, Leaf leaf) const {
  if (nodes_.empty()) return;
  struct Entry {
    std::uint32_t node;
    double gap;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, box_gap(nodes_[0].box)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.gap >= bound) continue;
    const Node& n = nodes_[e.node];
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) leaf(i);
      continue;
    }
    const std::uint32_t l = e.node + 1, r = n.first;
    const double gl = box_gap(nodes_[l].box), gr = box_gap(nodes_[r].box);
    // The nearer child on top of the stack.
    if (gl <= gr) {
      stack[top++] = {r, gr};
      stack[top++] = {l, gl};
    } else {
      stack[top++] = {l, gl};
      stack[top++] = {r, gr};
    }
  }
}

TriangleBvh::Nearest TriangleBvh::Query(const Vec3& p, double cap) const {
  Nearest best;
  best.distance_sq = std::isfinite(cap) ? cap * cap : std::numeric_limits<double>::infinity();
  Walk(
      best.distance_sq, [&](const mesh::Aabb& box) { return AabbDistanceSq(box, p); },
      [&](std::uint32_t i) {
        const auto& t = triangles_[i];
        const ClosestPoint cp = ClosestPointOnTriangle(p, t.a, t.b, t.c);
        const double d = DistSq(p, cp.point);
        if (d < best.distance_sq) {
          best.found = true;
          best.distance_sq = d;
          best.triangle = i;
          best.closest = cp;
        }
      });
  return best;
}

double TriangleBvh::CubeGapBelow(const Vec3& centre, double half, double cap) const {
  double best = cap;
  // Every triangle's gap is at least its box's, so at least its node's.
  Walk(
      best, [&](const mesh::Aabb& box) { return CubeAabbGap(box, centre, half); },
      [&](std::uint32_t i) { best = std::min(best, CubeTriangleGapBelow(centre, half, triangles_[i])); });
  return best;
}

// ---------------------------------------------------------------- kd-tree

PointKdTree::PointKdTree(std::vector<Vec3> points) : points_(std::move(points)), bounds_(EmptyAabb()) {
  for (const auto& p : points_) Grow(bounds_, p);
  axis_.assign(points_.size(), 0);
  boxes_.assign(points_.size(), EmptyAabb());
  Build(0, points_.size(), 0);
}

void PointKdTree::Build(std::size_t begin, std::size_t end, int depth) {
  // depth bounds recursion at log2(n) levels.
  if (end <= begin) return;
  mesh::Aabb box = EmptyAabb();
  for (std::size_t i = begin; i < end; ++i) Grow(box, points_[i]);
  if (end - begin == 1) {
    boxes_[begin] = box;
    return;
  }
  const Vec3 size = box.max - box.min;
  const std::uint8_t axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
  auto key = [axis](const Vec3& v) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); };
  const std::size_t mid = begin + (end - begin) / 2;
  std::nth_element(points_.begin() + static_cast<std::ptrdiff_t>(begin),
                   points_.begin() + static_cast<std::ptrdiff_t>(mid),
                   points_.begin() + static_cast<std::ptrdiff_t>(end),
                   [&](const Vec3& l, const Vec3& r) { return key(l) < key(r); });
  axis_[mid] = axis;
  boxes_[mid] = box;
  Build(begin, mid, depth + 1);
  Build(mid + 1, end, depth + 1);
}

template <typename BoxSq, typename PointSq>
void PointKdTree::Search(std::size_t begin, std::size_t end, const Vec3& p, BoxSq box_sq, PointSq dist_sq,
                         double& best_sq) const {
  if (begin >= end) return;
  const std::size_t mid = begin + (end - begin) / 2;
  // Prune on the subtree's tight box: far more selective than the split
  // plane alone when the points lie on a surface far from the query.
  if (box_sq(boxes_[mid]) >= best_sq) return;
  const Vec3& m = points_[mid];
  const double d = dist_sq(m);
  if (d < best_sq) best_sq = d;
  if (end - begin == 1) return;
  const int axis = axis_[mid];
  const double diff = axis == 0 ? p.x - m.x : (axis == 1 ? p.y - m.y : p.z - m.z);
  if (diff < 0) {
    Search(begin, mid, p, box_sq, dist_sq, best_sq);
    Search(mid + 1, end, p, box_sq, dist_sq, best_sq);
  } else {
    Search(mid + 1, end, p, box_sq, dist_sq, best_sq);
    Search(begin, mid, p, box_sq, dist_sq, best_sq);
  }
}

double PointKdTree::NearestSq(const Vec3& p, double cap) const {
  double best = std::isfinite(cap) ? cap * cap : std::numeric_limits<double>::infinity();
  Search(
      0, points_.size(), p, [&](const mesh::Aabb& box) { return AabbDistanceSq(box, p); },
      [&](const Vec3& q) { return DistSq(p, q); }, best);
  return best;
}

double PointKdTree::CubeNearestSq(const Vec3& centre, double half, double cap) const {
  double best = std::isfinite(cap) ? cap * cap : std::numeric_limits<double>::infinity();
  const mesh::Aabb cube{centre - Vec3{half, half, half}, centre + Vec3{half, half, half}};
  Search(
      0, points_.size(), centre,
      [&](const mesh::Aabb& box) {
        const double gap = CubeAabbGap(box, centre, half);
        return gap * gap;
      },
      [&](const Vec3& q) { return AabbDistanceSq(cube, q); }, best);
  return best;
}

}  // namespace tools::site::geo
