// Closed STL meshes as site obstacles.
#include "tools/site/obstacles.hpp"

#include <algorithm>
#include <cmath>

#include "tools/site/obstacle_common.hpp"

namespace tools::site {
namespace {

using detail::Quoted;

// A closed triangle mesh: distance from the BVH (the nearest triangle),
// inside/outside from the winding number (mesh::WindingQuery), which is
// right for overlapping shells and folds too. Every triangle lies in the
// solid {|w| >= 0.5} or on its boundary, and that boundary is made of
// triangles, so the nearest-triangle distance is exact outside and a lower
// bound on the depth inside.
class MeshObstacle final : public Obstacle {
 public:
  explicit MeshObstacle(const mesh::Mesh& m) : source_(m.source), bvh_(m.triangles), winding_(m.triangles) {
    bounds_ = bvh_.bounds();
  }

  ObstacleKind Kind() const override { return ObstacleKind::kMesh; }
  std::string Describe() const override {
    return "mesh" + Quoted(name()) + ": " + std::to_string(bvh_.triangles().size()) + " triangles from " + source_;
  }
  Probe Query(const Vec3& p, double cap) const override {
    if (geo::AabbDistanceSq(bounds_, p) >= cap * cap) return {cap, 0};  // outside the box: outside the solid
    const auto n = bvh_.Query(p, cap);
    // No triangle nearer than cap: the distance (outside) or the depth
    // (inside) is at least cap.
    const double d = n.found ? std::sqrt(n.distance_sq) : cap;
    if (d == 0 || winding_.Inside(p)) return {0, d};
    return {std::min(d, cap), 0};
  }
  bool Inside(const Vec3& p) const override { return geo::AabbDistanceSq(bounds_, p) == 0 && winding_.Inside(p); }
  bool InsideIndependent(const Vec3& p) const override {
    return geo::AabbDistanceSq(bounds_, p) == 0 && std::fabs(mesh::WindingNumber(bvh_.triangles(), p)) >= 0.5;
  }
  std::size_t InsideIndependentCost() const override { return bvh_.triangles().size(); }
  mesh::Aabb Bounds() const override { return bounds_; }
  std::vector<mesh::Triangle> Triangulate() const override { return bvh_.triangles(); }

 private:
  std::string source_;
  geo::TriangleBvh bvh_;
  mesh::WindingQuery winding_;
  mesh::Aabb bounds_;
};

}  // namespace

std::unique_ptr<Obstacle> MakeMesh(const mesh::Mesh& world_mesh) { return std::make_unique<MeshObstacle>(world_mesh); }

}  // namespace tools::site
