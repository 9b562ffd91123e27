// Triangle meshes for the host tools: STL input (binary and ASCII), and the
// exact geometry queries that the site and machine generators build on.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/common/vec3.hpp"

namespace tools::mesh {

struct Triangle {
  Vec3 a, b, c;
};

struct Mesh {
  std::vector<Triangle> triangles;
  std::string source;  // file it came from, for messages
};

struct Aabb {
  Vec3 min, max;
};

// Vertex coordinates, once scaled to metres, lie within ±kMaxVertexCoordM:
// bounded like the description files' numbers, so later arithmetic stays
// finite and exact enough.
inline constexpr double kMaxVertexCoordM = 10000;

// Binary or ASCII STL, told apart by content, not by the "solid" prefix
// alone. Throws ToolError naming the file, and the line (ASCII) or the
// triangle index / byte offset (binary), for a missing, empty, malformed or
// truncated file (a binary triangle count that disagrees with the size), or
// non-finite or out-of-range coordinates. `scale` converts file units to
// metres.
Mesh LoadStl(const std::string& path, double scale = 1.0);

// Parses STL bytes already in memory; `source` names them in messages.
Mesh ParseStl(const std::vector<std::uint8_t>& bytes, const std::string& source, double scale = 1.0);

// Writers, for test data and for tools that export geometry. Binary STL
// stores float32: coordinates that are not exactly representable move by up
// to 6e-8 relative.
std::vector<std::uint8_t> BinaryStl(const Mesh& mesh, const std::string& header = "stickslip");
std::string AsciiStl(const Mesh& mesh, const std::string& name = "stickslip");

// Throws ToolError (what: e.g. "obstacles[3]") unless every edge is shared by
// exactly two triangles with opposite orientation: a closed solid. Vertices
// are matched by exact coordinates (STL repeats them bit for bit).
void RequireClosed(const Mesh& mesh, const std::string& what);

// Closed, and the triangles face outwards (positive enclosed volume).
double SignedVolume(const Mesh& mesh);

Aabb Bounds(const Mesh& mesh);

// Exact Euclidean distance from p to the triangle (closest-point method).
// Degenerate (zero-area) triangles are measured as their edges.
double PointTriangleDistance(const Vec3& p, const Triangle& t);

// Closest point of the triangle to p.
Vec3 ClosestPointOnTriangle(const Vec3& p, const Triangle& t);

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

// Rotation from roll-pitch-yaw (radians): R = Rz(yaw) * Ry(pitch) * Rx(roll),
// applied to v. The same convention for every posed thing in the tools.
Vec3 RotateRpy(const Vec3& v, const Vec3& rpy_rad);

// Applies a rigid pose (rotation given as roll-pitch-yaw in radians, then
// translation in metres) to every vertex.
Mesh Transformed(const Mesh& mesh, const Vec3& rpy_rad, const Vec3& translation_m);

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
