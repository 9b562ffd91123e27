// MeshQuery: distances to one mesh through a bounding-volume hierarchy, and
// its inside/outside through the winding number.
#pragma once

#include <cstdint>
#include <vector>

#include "tools/common/mesh_types.hpp"
#include "tools/common/mesh_winding.hpp"

namespace tools::mesh {

// Fast exact queries on one mesh: a bounding-volume hierarchy for distances,
// and the winding number (WindingQuery) for inside/outside, right for closed
// meshes even when they intersect or fold onto themselves. Build once, query
// many points; safe to query from several threads.
class MeshQuery {
 public:
  explicit MeshQuery(const Mesh& mesh);

  // Unsigned distance from p to the surface.
  double SurfaceDistance(const Vec3& p) const;
  // Negative inside, positive outside (closed meshes only): the magnitude is
  // the distance to the nearest triangle.
  double SignedDistance(const Vec3& p) const;
  // Distance to the solid: 0 inside (closed meshes only).
  double SolidDistance(const Vec3& p) const;
  bool Inside(const Vec3& p) const;
  const Aabb& bounds() const { return bounds_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }

 private:
  struct Node {
    Aabb box;
    std::uint32_t first = 0;            // leaf: first index into order_
    std::uint32_t count = 0;            // leaf: triangle count; 0 for an inner node
    std::uint32_t left = 0, right = 0;  // inner: children
  };
  struct Hit {
    double d2;
    std::uint32_t tri;
    int feature;  // 0..2 vertex a,b,c; 3..5 edge ab,bc,ca; 6 face
    Vec3 point;
  };
  std::uint32_t Build(std::uint32_t first, std::uint32_t count, std::vector<Vec3>& centroids);
  Hit Closest(const Vec3& p) const;

  std::vector<Triangle> triangles_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
  WindingQuery winding_;
  Aabb bounds_{};
};

}  // namespace tools::mesh
