// The triangle tests of the coverage certificate's cells: does a surface
// triangle meet a box, and the part of it inside the box.
#pragma once

#include "tools/common/mesh.hpp"
#include "tools/common/vec3.hpp"

namespace tools::machine {

// A surface triangle with its normal (unnormalised) and box.
struct SurfaceTriangle {
  Vec3 a, b, c, n;
  mesh::Aabb box;
};

// Whether the triangle meets the closed box [lo, hi] (within 1e-9 m).
bool TriBoxOverlap(const SurfaceTriangle& t, const Vec3& lo, const Vec3& hi);

// Sutherland–Hodgman clip of a triangle to a closed box (slightly grown, so
// the kept part is a superset). Writes up to 16 vertices to out and returns
// the polygon's vertex count.
int ClipTriangleToBox(const SurfaceTriangle& t, const Vec3& lo, const Vec3& hi, Vec3* out);

}  // namespace tools::machine
