// Inside/outside of closed meshes by the generalised winding number: the
// exact solid-angle sum, and a fast ray-casting query over its own BVH whose
// every crossing decision is certified.
#pragma once

#include <cstdint>
#include <vector>

#include "tools/common/mesh_types.hpp"

namespace tools::mesh {

// Inside test for a closed mesh: |generalised winding number| >= 0.5 (the
// solid-angle sum below). O(triangles) per call; use WindingQuery or
// MeshQuery for many points.
bool PointInsideClosedMesh(const Mesh& mesh, const Vec3& p);

// Generalised winding number (Jacobson et al. 2013): the sum of the
// triangles' signed solid angles seen from p over 4π (van Oosterom &
// Strackee). For a closed mesh it is the number of times the surface wraps
// around p: 1 inside a simple outward shell, 2 where two shells overlap, 0
// outside, whatever the mesh's self-intersections and folds.
double WindingNumber(const std::vector<Triangle>& triangles, const Vec3& p);
double WindingNumber(const Mesh& mesh, const Vec3& p);

// The same winding number, fast, for a closed mesh (every edge shared by two
// oppositely oriented triangles; RequireClosed): the signed count of surface
// crossings along a ray from p. Every crossing decision is certified against
// a floating-point error bound; a ray that passes too near an edge, a vertex
// or p itself is discarded for another direction, and after all directions
// the solid-angle sum decides. Safe to query from several threads.
class WindingQuery {
 public:
  WindingQuery() = default;
  explicit WindingQuery(std::vector<Triangle> triangles);

  // Integer-valued for a closed mesh.
  double Winding(const Vec3& p) const;
  // The solid is where |winding| >= 0.5: the union of overlapping shells,
  // and inverted (folded) parts count as solid too.
  bool Inside(const Vec3& p) const;
  const std::vector<Triangle>& triangles() const { return triangles_; }

 private:
  struct Node {
    Aabb box;                 // inflated slightly: the ray test must never miss
    std::uint32_t first = 0;  // leaf: first triangle; inner: right child (left is this + 1)
    std::uint32_t count = 0;  // > 0: leaf
  };
  std::uint32_t Build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3>& centroids);
  // False when some crossing could not be certified.
  bool CastRay(const Vec3& p, const Vec3& dir, int& winding) const;

  std::vector<Triangle> triangles_;
  std::vector<Node> nodes_;
};

}  // namespace tools::mesh
