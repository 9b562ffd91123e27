// Exact geometric queries behind the site obstacles: axis-aligned boxes,
// closest points on triangles (with the feature they lie on), a triangle
// BVH and a point kd-tree.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tools/common/mesh.hpp"
#include "tools/common/rotation.hpp"
#include "tools/common/vec3.hpp"

namespace tools::site::geo {

inline double Min3(double a, double b, double c) { return a < b ? (a < c ? a : c) : (b < c ? b : c); }
inline double Max3(double a, double b, double c) { return a > b ? (a > c ? a : c) : (b > c ? b : c); }

mesh::Aabb EmptyAabb();
void Grow(mesh::Aabb& box, const Vec3& p);
void Grow(mesh::Aabb& box, const mesh::Aabb& other);
bool IsEmpty(const mesh::Aabb& box);
// Squared distance from p to the box (0 inside).
double AabbDistanceSq(const mesh::Aabb& box, const Vec3& p);

// Solid axis-aligned box centred at the origin with half extents h: exact
// distance outside, exact depth (distance to the boundary) inside.
struct BoxProbe {
  double distance = 0;
  double depth = 0;
};
BoxProbe ProbeCentredBox(const Vec3& p, const Vec3& half);

// A lower bound on the distance between a world-aligned cube (half edge
// cube_half) and a solid box of half extents box_half, centred at the
// origin of a frame whose axes are rotation's columns; local_centre is the
// cube's centre in that frame. The better of two gaps, each a lower bound:
// to the cube's bounding box in the box's frame (exact when the frames are
// aligned), and across the box's supporting plane at its point nearest the
// centre (the box is convex, so it lies behind that plane). -1 when the
// centre is inside.
double CubeToBoxGap(const Rot3& rotation, const Vec3& local_centre, const Vec3& box_half, double cube_half);

// The gap between a world-aligned cube (half edge cube_half) and a convex
// solid behind the plane through the solid's point nearest the cube's
// centre, normal to `offset`: the centre minus that point, in the frame whose
// axes are rotation's columns (not zero). A lower bound on the cube's
// distance to the solid; may be negative.
double GapAcrossSupportPlane(const Rot3& rotation, const Vec3& offset, double cube_half);

// The 12 triangles of a box, outward-facing (counter-clockwise seen from
// outside), local corners min..max transformed by `to_world`.
template <typename ToWorld>
void AppendBoxTriangles(const Vec3& lo, const Vec3& hi, ToWorld to_world, std::vector<mesh::Triangle>& out) {
  Vec3 c[8];
  for (int i = 0; i < 8; ++i) {
    c[i] = to_world(Vec3{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  }
  static constexpr int kFaces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : kFaces) {
    out.push_back({c[f[0]], c[f[1]], c[f[2]]});
    out.push_back({c[f[0]], c[f[2]], c[f[3]]});
  }
}

// Where on a triangle the closest point lies.
enum class Feature : std::uint8_t { kFace, kVertexA, kVertexB, kVertexC, kEdgeAB, kEdgeBC, kEdgeCA };

struct ClosestPoint {
  Vec3 point;
  Feature feature = Feature::kFace;
};

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection
// §5.1.5); degenerate triangles fall back to their edges.
ClosestPoint ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// A lower bound on the distance from any point of the world-aligned cube
// centre ± half to triangle t (0 when they may touch): the best of three
// gaps, each a lower bound. To t's bounding box; and between the two
// projected onto t's normal, and onto the offset from t's point nearest the
// centre (each from the projected corners and vertices, so rounding in
// either direction cannot make it claim too much). Facing t's face the
// last two are the cube's exact gap, where the Lipschitz bound from the
// centre gives up (√3 - 1) half.
double CubeTriangleGapBelow(const Vec3& centre, double half, const mesh::Triangle& t);

// Bounding volume hierarchy over a triangle soup for nearest-triangle
// queries.
class TriangleBvh {
 public:
  TriangleBvh() = default;
  explicit TriangleBvh(std::vector<mesh::Triangle> triangles);

  struct Nearest {
    bool found = false;
    double distance_sq = 0;
    std::size_t triangle = 0;
    ClosestPoint closest;
  };
  // The nearest triangle strictly closer than `cap` (found = false if none).
  Nearest Query(const Vec3& p, double cap) const;
  // min(cap, the least CubeTriangleGapBelow over the triangles): a lower
  // bound on the distance from the cube centre ± half to the nearest one.
  double CubeGapBelow(const Vec3& centre, double half, double cap) const;

  const std::vector<mesh::Triangle>& triangles() const { return triangles_; }
  mesh::Aabb bounds() const { return nodes_.empty() ? EmptyAabb() : nodes_[0].box; }

 private:
  struct Node {
    mesh::Aabb box;
    std::uint32_t first = 0;  // leaf: first triangle; inner: right child (left is this + 1)
    std::uint32_t count = 0;  // > 0: leaf
  };
  std::uint32_t Build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3>& centroids);
  template <typename BoxGap, typename Leaf>
  void Walk(const double& bound, BoxGap box_gap, Leaf leaf) const;

  std::vector<mesh::Triangle> triangles_;
  std::vector<Node> nodes_;
};

// kd-tree over points for nearest-neighbour distance.
class PointKdTree {
 public:
  PointKdTree() = default;
  explicit PointKdTree(std::vector<Vec3> points);
  // Squared distance to the nearest point, or cap*cap when none is closer.
  double NearestSq(const Vec3& p, double cap) const;
  // The same from the world-aligned cube centre ± half: its exact squared
  // distance to the nearest point, or cap*cap when none is closer.
  double CubeNearestSq(const Vec3& centre, double half, double cap) const;
  const std::vector<Vec3>& points() const { return points_; }
  mesh::Aabb bounds() const { return bounds_; }

 private:
  void Build(std::size_t begin, std::size_t end, int depth);
  // best_sq = min(best_sq, the least dist_sq over the points), pruning every
  // subtree whose box's box_sq is not below it; p orders the children.
  template <typename BoxSq, typename PointSq>
  void Search(std::size_t begin, std::size_t end, const Vec3& p, BoxSq box_sq, PointSq dist_sq, double& best_sq) const;

  std::vector<Vec3> points_;
  std::vector<std::uint8_t> axis_;  // split axis of each subtree's median element
  std::vector<mesh::Aabb> boxes_;   // tight box of each subtree, at its median element
  mesh::Aabb bounds_;
};

}  // namespace tools::site::geo
