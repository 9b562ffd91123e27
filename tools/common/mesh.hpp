// Triangle meshes for the host tools: STL input (binary and ASCII), and the
// exact geometry queries that the site and machine generators build on.
#pragma once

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

// Throws ToolError (what: e.g. "obstacles[3]") unless every edge is shared by
// exactly two triangles with opposite orientation: a closed solid.
void RequireClosed(const Mesh& mesh, const std::string& what);

Aabb Bounds(const Mesh& mesh);

// Exact Euclidean distance from p to the triangle (closest-point method).
double PointTriangleDistance(const Vec3& p, const Triangle& t);

// Inside test for a closed mesh (generalised winding number, robust to
// points near edges).
bool PointInsideClosedMesh(const Mesh& mesh, const Vec3& p);

// Applies a rigid pose (rotation given as roll-pitch-yaw in radians, then
// translation in metres) to every vertex.
Mesh Transformed(const Mesh& mesh, const Vec3& rpy_rad, const Vec3& translation_m);

}  // namespace tools::mesh
