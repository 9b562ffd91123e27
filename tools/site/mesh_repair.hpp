// Repair of the triangle soups real files hold: vertices welded within a
// tolerance, zero-area and duplicated triangles taken out of the surface,
// faces oriented consistently (outwards where a shell is closed), and every
// hole closed by a cap so the surface bounds a solid. What was done is
// counted for the user (RepairReport::Summary).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "tools/common/mesh_types.hpp"

namespace tools::site {

struct RepairReport {
  std::size_t input_triangles = 0;
  std::size_t input_vertices = 0;   // distinct corner positions in the file
  std::size_t welded_vertices = 0;  // of those, moved onto another within the tolerance
  double weld_tolerance_m = 0;
  double weld_shift_m = 0;     // the largest distance a vertex moved
  std::size_t degenerate = 0;  // zero area (repeated or exactly collinear corners)
  std::size_t duplicates = 0;  // the same three vertices as an earlier triangle
  std::size_t flipped = 0;     // turned around to agree with their neighbours / face outwards
  std::size_t components = 0;
  std::size_t non_manifold_edges = 0;     // shared by more than two triangles
  std::size_t orientation_conflicts = 0;  // edges no orientation can make agree (Moebius-like)
  std::size_t holes = 0;                  // boundary cycles closed by a cap
  std::size_t hole_edges = 0;
  double hole_max_off_plane_m = 0;  // the least flat hole: its corners' distance from its mean plane

  bool Changed() const { return welded_vertices + degenerate + duplicates + flipped + holes > 0; }
  std::string Summary() const;
};

struct RepairedMesh {
  std::vector<mesh::Triangle> surface;  // proper triangles, consistently oriented
  std::vector<mesh::Triangle> slivers;  // zero-area triangles: out of the surface, still obstacle points
  std::vector<mesh::Triangle> caps;     // fans closing the holes: surface + caps is closed
  RepairReport report;
};

// weld_m >= 0: corners closer than this become one vertex (0: exact
// matches only).
RepairedMesh RepairMesh(const mesh::Mesh& mesh, double weld_m);

namespace detail {

// Exactly collinear corners (CGAL's exact predicate; a float cross product
// cannot tell zero area from rounding).
bool ExactlyCollinear(const Vec3& a, const Vec3& b, const Vec3& c);

// The directed edges the triangles leave uncancelled (u->v without a
// matching v->u), split into closed cycles, each capped by a fan from its
// centroid; fills caps, holes, hole_edges and hole_max_off_plane_m.
struct IndexedTriangle {
  std::size_t v[3];
};
void CloseHoles(const std::vector<Vec3>& vertices, const std::vector<IndexedTriangle>& tris, RepairedMesh& out);

}  // namespace detail

}  // namespace tools::site
