// Triangle meshes as site obstacles: solids (the repaired surface closed by
// its caps) and sheets (the surface itself, optionally thickened).
#include <algorithm>
#include <cmath>

#include "tools/site/obstacle_common.hpp"
#include "tools/site/obstacles.hpp"

namespace tools::site {
namespace {

using detail::Quoted;

std::vector<mesh::Triangle> Joined(std::initializer_list<const std::vector<mesh::Triangle>*> parts) {
  std::vector<mesh::Triangle> all;
  for (const auto* p : parts) all.insert(all.end(), p->begin(), p->end());
  return all;
}

mesh::Aabb Inflated(mesh::Aabb b, double r) {
  b.min = b.min - Vec3{r, r, r};
  b.max = b.max + Vec3{r, r, r};
  return b;
}

// The bounds let the user see whether the up axis and scale were right.
std::string Describe(const std::string& name, const MeshShape& s, const char* what, const mesh::Aabb& b) {
  return "mesh" + Quoted(name) + " (" + what + ") from " + s.source + ": " + s.report + "; world bounds " +
         detail::FmtVec(b.min) + " to " + detail::FmtVec(b.max) + " m";
}

// A solid: surface and caps are closed, so the winding number
// (mesh::WindingQuery, certified ray crossings) is an integer and the solid
// is {|w| >= 0.5}: the union of overlapping shells, folds included. The
// distance is to the nearest triangle (surface, cap or dropped sliver):
// every one lies in the solid or on its boundary, and the boundary is made
// of them, so it is exact outside and a lower bound on the depth inside.
// The solid is dilated by grow (the weld's largest move), so it contains the
// file's own triangles too.
class MeshSolid final : public Obstacle {
 public:
  explicit MeshSolid(const MeshShape& s)
      : shape_(s),
        bvh_(Joined({&s.surface, &s.caps, &s.slivers})),
        winding_(Joined({&s.surface, &s.caps})),
        grow_(s.shift_m) {
    bounds_ = Inflated(bvh_.bounds(), grow_);
    shape_.surface.clear();
    shape_.slivers.clear();
  }

  ObstacleKind Kind() const override { return ObstacleKind::kMesh; }
  std::string Describe() const override { return site::Describe(name(), shape_, "solid", bounds_); }
  Probe Query(const Vec3& p, double cap) const override {
    if (geo::AabbDistanceSq(bounds_, p) >= cap * cap) return {cap, 0};  // outside the box: outside the solid
    const auto n = bvh_.Query(p, cap + grow_);
    // No triangle nearer than cap + grow: the distance (outside) or the
    // depth (inside) is at least that.
    const double d = n.found ? std::sqrt(n.distance_sq) : cap + grow_;
    if (d <= grow_) return {0, grow_ - d};
    if (winding_.Inside(p)) return {0, d};
    return {std::min(d - grow_, cap), 0};
  }
  double CubeDistanceBelow(const Vec3& centre, double half, double cap) const override {
    return detail::CubeGapToBoundary(*this, bvh_, grow_, centre, half, cap);
  }
  bool Inside(const Vec3& p) const override {
    return geo::AabbDistanceSq(bounds_, p) == 0 && (winding_.Inside(p) || NearSurface(p));
  }
  bool InsideIndependent(const Vec3& p) const override {
    return geo::AabbDistanceSq(bounds_, p) == 0 &&
           (std::fabs(mesh::WindingNumber(winding_.triangles(), p)) >= 0.5 || NearSurface(p));
  }
  std::size_t InsideIndependentCost() const override { return winding_.triangles().size(); }
  mesh::Aabb Bounds() const override { return bounds_; }
  std::vector<mesh::Triangle> Triangulate() const override { return winding_.triangles(); }

 private:
  bool NearSurface(const Vec3& p) const { return grow_ > 0 && bvh_.Query(p, grow_).found; }

  MeshShape shape_;  // source and report
  geo::TriangleBvh bvh_;
  mesh::WindingQuery winding_;
  double grow_;
  mesh::Aabb bounds_;
};

// A sheet: the points within half the thickness of the surface (exact).
class MeshSheet final : public Obstacle {
 public:
  explicit MeshSheet(const MeshShape& s)
      : shape_(s), bvh_(Joined({&s.surface, &s.slivers})), radius_(s.thickness_m / 2 + s.shift_m) {
    bounds_ = Inflated(bvh_.bounds(), radius_);
    shape_.surface.clear();
    shape_.slivers.clear();
  }

  ObstacleKind Kind() const override { return ObstacleKind::kMesh; }
  std::string Describe() const override { return site::Describe(name(), shape_, "sheet", bounds_); }
  Probe Query(const Vec3& p, double cap) const override {
    if (geo::AabbDistanceSq(bounds_, p) >= cap * cap) return {cap, 0};
    const auto n = bvh_.Query(p, cap + radius_);
    const double d = n.found ? std::sqrt(n.distance_sq) : cap + radius_;
    if (d <= radius_) return {0, radius_ - d};
    return {std::min(d - radius_, cap), 0};
  }
  double CubeDistanceBelow(const Vec3& centre, double half, double cap) const override {
    return detail::CubeGapToBoundary(*this, bvh_, radius_, centre, half, cap);
  }
  bool Inside(const Vec3& p) const override { return radius_ > 0 && bvh_.Query(p, radius_).found; }
  mesh::Aabb Bounds() const override { return bounds_; }
  // Open: the surface itself (the thickness is not drawn).
  std::vector<mesh::Triangle> Triangulate() const override { return bvh_.triangles(); }

 private:
  MeshShape shape_;
  geo::TriangleBvh bvh_;
  double radius_;
  mesh::Aabb bounds_;
};

}  // namespace

std::unique_ptr<Obstacle> MakeMeshShape(const MeshShape& shape) {
  if (shape.solid) return std::make_unique<MeshSolid>(shape);
  return std::make_unique<MeshSheet>(shape);
}

std::unique_ptr<Obstacle> MakeMesh(const mesh::Mesh& world_mesh) {
  MeshShape s;
  s.surface = world_mesh.triangles;
  s.source = world_mesh.source;
  s.report = std::to_string(world_mesh.triangles.size()) + " triangles";
  return MakeMeshShape(s);
}

}  // namespace tools::site
