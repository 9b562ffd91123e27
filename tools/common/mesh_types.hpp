// The triangle-mesh types of the host tools: what an STL file becomes and
// what the geometry queries (mesh_geometry, mesh_winding, mesh_query) take.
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

// Vertex coordinates, once scaled to metres, lie within ±kMaxVertexCoordM:
// bounded like the description files' numbers, so later arithmetic stays
// finite and exact enough.
inline constexpr double kMaxVertexCoordM = 10000;

}  // namespace tools::mesh
