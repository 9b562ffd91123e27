// The triangle-mesh types of the host tools: what an STL file becomes and
// what the geometry queries (mesh_geometry, mesh_winding, mesh_query) take.
#pragma once

#include <cmath>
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
  // How far any vertex may lie from the point the file itself gives, from
  // rounding while reading (a reader that stores 32-bit floats rounds text
  // far more than one that keeps doubles). An obstacle grows by it.
  double coordinate_error_m = 0;
};

struct Aabb {
  Vec3 min, max;
};

// Vertex coordinates, once scaled to metres (and shifted into the local
// frame, for a file in survey coordinates), lie within ±kMaxVertexCoordM:
// bounded like the description files' numbers, so later arithmetic stays
// finite and exact enough.
inline constexpr double kMaxVertexCoordM = 10000;

// A file's own coordinates, before that shift, lie within ±kMaxFileCoordM:
// every projected CRS (UTM northings reach 10,000 km) fits.
inline constexpr double kMaxFileCoordM = 2e7;

// The rounding bound of a vertex read as (x, y, z) with relative precision
// `unit_roundoff` per coordinate, from coordinates up to max_abs_m: at most
// half a unit in the last place per axis, so sqrt(3) of it in distance.
inline double RoundingErrorM(double max_abs_m, double unit_roundoff) {
  return std::sqrt(3.0) * max_abs_m * unit_roundoff;
}

// Unit roundoffs: half the gap between neighbouring values, relative.
inline constexpr double kFloatRoundoff = 0x1p-24;
inline constexpr double kDoubleRoundoff = 0x1p-53;

}  // namespace tools::mesh
