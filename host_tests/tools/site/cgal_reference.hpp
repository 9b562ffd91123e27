// The exact distance to a solid or a sheet computed by CGAL (an AABB tree of
// the triangles and Side_of_triangle_mesh), sharing no code with the site
// tools, for checking their maps.
#pragma once

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "tools/common/mesh_types.hpp"

namespace site_test {

class CgalReference {
  using K = CGAL::Epick;
  using Point = K::Point_3;
  using SurfaceMesh = CGAL::Surface_mesh<Point>;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  using Side = CGAL::Side_of_triangle_mesh<SurfaceMesh, K>;

 public:
  // solid: the closed, outward triangles bound the solid. Otherwise the
  // obstacle is the points within radius_m of the triangles.
  CgalReference(const std::vector<tools::mesh::Triangle>& tris, bool solid, double radius_m = 0) : radius_(radius_m) {
    std::map<std::tuple<double, double, double>, SurfaceMesh::Vertex_index> ids;
    auto id = [&](const tools::Vec3& v) {
      const auto key = std::make_tuple(v.x, v.y, v.z);
      const auto it = ids.find(key);
      if (it != ids.end()) return it->second;
      const auto i = mesh_.add_vertex(Point(v.x, v.y, v.z));
      ids.emplace(key, i);
      return i;
    };
    for (const auto& t : tris) {
      if (mesh_.add_face(id(t.a), id(t.b), id(t.c)) == SurfaceMesh::null_face()) {
        throw std::runtime_error("reference mesh is not an oriented manifold");
      }
    }
    tree_ = std::make_unique<Tree>(faces(mesh_).first, faces(mesh_).second, mesh_);
    tree_->accelerate_distance_queries();
    if (solid) side_ = std::make_unique<Side>(mesh_);
  }

  double Distance(const tools::Vec3& p) const {
    const Point q(p.x, p.y, p.z);
    if (side_ && (*side_)(q) != CGAL::ON_UNBOUNDED_SIDE) return 0;
    return std::max(0.0, std::sqrt(CGAL::to_double(tree_->squared_distance(q))) - radius_);
  }

 private:
  SurfaceMesh mesh_;
  std::unique_ptr<Tree> tree_;
  std::unique_ptr<Side> side_;
  double radius_;
};

}  // namespace site_test
