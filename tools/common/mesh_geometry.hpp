// Whole-mesh checks and measures (closedness, volume, bounds), the exact
// closest point on one triangle, and posing a mesh rigidly.
#pragma once

#include <string>

#include "tools/common/mesh_types.hpp"

namespace tools::mesh {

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

// Applies a rigid pose (rotation given as roll-pitch-yaw in radians, the
// convention of tools::Rot3::FromRpy, then translation in metres) to every
// vertex.
Mesh Transformed(const Mesh& mesh, const Vec3& rpy_rad, const Vec3& translation_m);

}  // namespace tools::mesh
