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

// Binary or ASCII STL, told apart by content, not by the "solid" prefix
// alone. Throws ToolError naming the file, and the line (ASCII) or the
// triangle index / byte offset (binary), for a missing, empty, malformed or
// truncated file, or non-finite coordinates. `scale` converts file units to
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

// Inside test for a closed mesh (generalised winding number, robust to
// points near edges). O(triangles) per call; use MeshQuery for many points.
bool PointInsideClosedMesh(const Mesh& mesh, const Vec3& p);

// Generalised winding number: 1 inside a closed outward mesh, 0 outside.
double WindingNumber(const Mesh& mesh, const Vec3& p);

// Rotation from roll-pitch-yaw (radians): R = Rz(yaw) * Ry(pitch) * Rx(roll),
// applied to v. The same convention for every posed thing in the tools.
Vec3 RotateRpy(const Vec3& v, const Vec3& rpy_rad);

// Applies a rigid pose (rotation given as roll-pitch-yaw in radians, then
// translation in metres) to every vertex.
Mesh Transformed(const Mesh& mesh, const Vec3& rpy_rad, const Vec3& translation_m);

// Fast exact queries on one mesh: a bounding-volume hierarchy for distances,
// and the angle-weighted pseudo-normal sign test (Baerentzen & Aanaes 2005)
// for inside/outside, which is exact for closed meshes. Build once, query
// many points; safe to query from several threads.
class MeshQuery {
 public:
  explicit MeshQuery(const Mesh& mesh);

  // Unsigned distance from p to the surface.
  double SurfaceDistance(const Vec3& p) const;
  // Negative inside, positive outside (closed meshes only).
  double SignedDistance(const Vec3& p) const;
  // Distance to the solid: 0 inside (closed meshes only).
  double SolidDistance(const Vec3& p) const;
  bool Inside(const Vec3& p) const;
  const Aabb& bounds() const { return bounds_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }

 private:
  struct Node {
    Aabb box;
    std::uint32_t first = 0;  // leaf: first index into order_
    std::uint32_t count = 0;  // leaf: triangle count; 0 for an inner node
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
  // Per triangle: face normal, and pseudo-normals of its 3 vertices and 3 edges.
  std::vector<Vec3> face_normal_;
  std::vector<Vec3> vertex_normal_;  // 3 per triangle
  std::vector<Vec3> edge_normal_;    // 3 per triangle
  Aabb bounds_{};
};

}  // namespace tools::mesh
