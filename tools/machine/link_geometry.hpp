// One link's solid geometry in the link's own frame: a union of posed
// primitives (box, cylinder, sphere, capsule) and closed STL meshes. It
// answers the exact queries the sphere generator needs (method §2,
// "spherical model"): distance to the solid, a lower bound on the depth of
// an inside point, and closed polyhedra that contain each part, on which the
// generator's coverage certificate is built.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tools/common/mesh.hpp"
#include "tools/common/rotation.hpp"
#include "tools/common/vec3.hpp"

namespace tools::machine {

enum class PartKind { kBox, kCylinder, kSphere, kCapsule, kMesh };

const char* PartKindName(PartKind kind);

struct Part {
  PartKind kind = PartKind::kBox;
  std::string what;                             // where it was described, e.g. "links.boom.geometry[1]"
  Rot3 rot;                                     // box, cylinder, capsule: local axes (cylinder/capsule along local z)
  Vec3 centre;                                  // box, cylinder, capsule, sphere: centre in the link frame
  Vec3 half;                                    // box: half extents
  double radius = 0;                            // cylinder, sphere, capsule
  double half_length = 0;                       // cylinder, capsule: half the axis segment
  std::shared_ptr<const mesh::MeshQuery> mesh;  // kMesh: triangles already in the link frame

  static Part Box(const Vec3& centre, const Vec3& size, const Vec3& rpy_rad = {});
  static Part Cylinder(const Vec3& from, const Vec3& to, double radius);
  static Part Capsule(const Vec3& from, const Vec3& to, double radius);
  static Part Sphere(const Vec3& centre, double radius);
  // The mesh must be closed (mesh::RequireClosed) and outward.
  static Part Mesh(const mesh::Mesh& m);

  // Negative inside (depth), positive outside (distance); exact.
  double SignedDistance(const Vec3& p) const;
  mesh::Aabb Bounds() const;
  double SurfaceArea() const;
};

// How finely curved parts are replaced by circumscribed polyhedra: the
// polyhedron's surface lies at most this far outside the true surface.
inline constexpr double kPolyhedronToleranceM = 0.002;

class LinkGeometry {
 public:
  void Add(Part part);
  const std::vector<Part>& parts() const { return parts_; }
  bool empty() const { return parts_.empty(); }

  // Exact Euclidean distance from p to the union (0 inside).
  double Distance(const Vec3& p) const;
  // Lower bound on the distance from p to the outside of the union: the
  // largest depth of p in any one part (0 when p is outside every part).
  double Depth(const Vec3& p) const;
  bool Inside(const Vec3& p) const { return Depth(p) > 0 || Distance(p) == 0; }
  mesh::Aabb Bounds() const;  // of the outer polyhedra

  // Closed polyhedra, one per part, each containing its part (exact for
  // boxes and meshes; circumscribed for curved parts, within
  // kPolyhedronToleranceM).
  const std::vector<std::vector<mesh::Triangle>>& OuterPolyhedra() const { return outer_; }
  // True if p may be inside the union of the outer polyhedra: never false
  // for a point that is inside one.
  bool MaybeInsideOuter(const Vec3& p) const;

  // Points on the true surface of every part, about `spacing_m` apart.
  std::vector<Vec3> SampleSurface(double spacing_m) const;

 private:
  std::vector<Part> parts_;
  std::vector<std::vector<mesh::Triangle>> outer_;
  std::vector<double> outer_radius_scale_;  // curved parts: outer radius / true radius
};

}  // namespace tools::machine
