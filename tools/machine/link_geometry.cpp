#include "tools/machine/link_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace tools::machine {
namespace {

using mesh::Aabb;
using mesh::Triangle;

constexpr double kPi = std::numbers::pi;

Aabb EmptyBox() {
  const double inf = std::numeric_limits<double>::infinity();
  return {{inf, inf, inf}, {-inf, -inf, -inf}};
}

void Grow(Aabb& b, const Vec3& v) {
  b.min = {std::min(b.min.x, v.x), std::min(b.min.y, v.y), std::min(b.min.z, v.z)};
  b.max = {std::max(b.max.x, v.x), std::max(b.max.y, v.y), std::max(b.max.z, v.z)};
}

std::vector<Triangle> BoxTriangles(const Part& p) {
  std::vector<Triangle> out;
  Vec3 v[8];
  for (int i = 0; i < 8; ++i) {
    const Vec3 local{(i & 1) ? p.half.x : -p.half.x, (i & 2) ? p.half.y : -p.half.y, (i & 4) ? p.half.z : -p.half.z};
    v[i] = p.rot.Apply(local) + p.centre;
  }
  // Corner index bits: x=1, y=2, z=4. Quads listed counter-clockwise from outside.
  const int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {1, 3, 7, 5}, {0, 4, 6, 2}};
  for (const auto& q : f) {
    out.push_back({v[q[0]], v[q[1]], v[q[2]]});
    out.push_back({v[q[0]], v[q[2]], v[q[3]]});
  }
  return out;
}

// Sides of a regular polygon that circumscribes a circle of radius r with
// its corners at most tol outside it.
int PolygonSides(double r, double tol) {
  const double half_angle = std::acos(r / (r + tol));
  return std::clamp(static_cast<int>(std::ceil(kPi / half_angle)), 12, 720);
}

// A prism around the local z axis from -h to +h, circumscribing radius r.
std::vector<Triangle> PrismTriangles(const Rot3& rot, const Vec3& centre, double r, double h, double& scale) {
  const int n = PolygonSides(r, kPolyhedronToleranceM);
  scale = 1.0 / std::cos(kPi / n);
  const double rr = r * scale;
  std::vector<Triangle> out;
  const Vec3 cb = rot.Apply({0, 0, -h}) + centre, ct = rot.Apply({0, 0, h}) + centre;
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * kPi * i / n, a1 = 2 * kPi * (i + 1) / n;
    const Vec3 b0 = rot.Apply({rr * std::cos(a0), rr * std::sin(a0), -h}) + centre;
    const Vec3 b1 = rot.Apply({rr * std::cos(a1), rr * std::sin(a1), -h}) + centre;
    const Vec3 t0 = rot.Apply({rr * std::cos(a0), rr * std::sin(a0), h}) + centre;
    const Vec3 t1 = rot.Apply({rr * std::cos(a1), rr * std::sin(a1), h}) + centre;
    out.push_back({b0, b1, t1});
    out.push_back({b0, t1, t0});
    out.push_back({ct, t0, t1});
    out.push_back({cb, b1, b0});
  }
  return out;
}

// An icosphere scaled so that every face plane is at least r from the
// centre: a convex polyhedron containing the ball.
std::vector<Triangle> BallTriangles(const Vec3& centre, double r, double& scale) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : v) p = Normalized(p);
  std::vector<std::array<Vec3, 3>> f;
  const std::size_t idx[20][3] = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                  {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                  {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (const auto& q : idx) f.push_back({v[q[0]], v[q[1]], v[q[2]]});
  auto min_plane = [&]() {
    double m = 1;
    for (const auto& tri : f) m = std::min(m, Dot(Normalized(Cross(tri[1] - tri[0], tri[2] - tri[0])), tri[0]));
    return m;
  };
  for (int level = 0; level < 5 && r * (1.0 / min_plane() - 1.0) > kPolyhedronToleranceM; ++level) {
    std::vector<std::array<Vec3, 3>> g;
    for (const auto& tri : f) {
      const Vec3 ab = Normalized(tri[0] + tri[1]), bc = Normalized(tri[1] + tri[2]), ca = Normalized(tri[2] + tri[0]);
      g.push_back({tri[0], ab, ca});
      g.push_back({ab, tri[1], bc});
      g.push_back({ca, bc, tri[2]});
      g.push_back({ab, bc, ca});
    }
    f.swap(g);
  }
  scale = 1.0 / min_plane();
  std::vector<Triangle> out;
  for (const auto& tri : f)
    out.push_back({tri[0] * (r * scale) + centre, tri[1] * (r * scale) + centre, tri[2] * (r * scale) + centre});
  return out;
}

// Points of a segment about `spacing` apart, ends included.
int Steps(double length, double spacing) { return std::max(1, static_cast<int>(std::ceil(length / spacing))); }

void SampleDisc(const Rot3& rot, const Vec3& centre, double r, double z, double spacing, std::vector<Vec3>& out) {
  const int rings = Steps(r, spacing);
  for (int k = 0; k <= rings; ++k) {
    const double rk = r * k / rings;
    const int n = k == 0 ? 1 : Steps(2 * kPi * rk, spacing);
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * i / n;
      out.push_back(rot.Apply({rk * std::cos(a), rk * std::sin(a), z}) + centre);
    }
  }
}

void SampleSide(const Rot3& rot, const Vec3& centre, double r, double h, double spacing, std::vector<Vec3>& out) {
  const int n = Steps(2 * kPi * r, spacing);
  const int m = Steps(2 * h, spacing);
  for (int j = 0; j <= m; ++j) {
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * i / n;
      out.push_back(rot.Apply({r * std::cos(a), r * std::sin(a), -h + 2 * h * j / m}) + centre);
    }
  }
}

// Fibonacci points on a sphere; `hemisphere` > 0 keeps local z >= 0, < 0
// keeps z <= 0 (the caps of a capsule).
void SampleBall(const Rot3& rot, const Vec3& centre, double r, double spacing, int hemisphere, std::vector<Vec3>& out) {
  const int n = std::max(12, static_cast<int>(std::ceil(4 * kPi * r * r / (spacing * spacing) * 1.2)));
  const double golden = kPi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n;
    const double rho = std::sqrt(std::max(0.0, 1 - z * z));
    if ((hemisphere > 0 && z < 0) || (hemisphere < 0 && z > 0)) continue;
    out.push_back(rot.Apply(Vec3{rho * std::cos(golden * i), rho * std::sin(golden * i), z} * r) + centre);
  }
  // The rim of a hemisphere, where it meets the cylinder.
  if (hemisphere != 0) SampleSide(rot, centre, r, 0, spacing, out);
}

}  // namespace

const char* PartKindName(PartKind kind) {
  switch (kind) {
    case PartKind::kBox: return "box";
    case PartKind::kCylinder: return "cylinder";
    case PartKind::kSphere: return "sphere";
    case PartKind::kCapsule: return "capsule";
    case PartKind::kMesh: return "mesh";
  }
  return "?";
}

Part Part::Box(const Vec3& centre, const Vec3& size, const Vec3& rpy_rad) {
  Part p;
  p.kind = PartKind::kBox;
  p.centre = centre;
  p.half = size * 0.5;
  p.rot = Rot3::FromRpy(rpy_rad);
  return p;
}

Part Part::Cylinder(const Vec3& from, const Vec3& to, double radius) {
  Part p;
  p.kind = PartKind::kCylinder;
  p.centre = (from + to) * 0.5;
  p.rot = Rot3::FromZAxis(to - from);
  p.radius = radius;
  p.half_length = Norm(to - from) * 0.5;
  return p;
}

Part Part::Capsule(const Vec3& from, const Vec3& to, double radius) {
  Part p = Cylinder(from, to, radius);
  p.kind = PartKind::kCapsule;
  if (p.half_length == 0) p.rot = Rot3{};
  return p;
}

Part Part::Sphere(const Vec3& centre, double radius) {
  Part p;
  p.kind = PartKind::kSphere;
  p.centre = centre;
  p.radius = radius;
  return p;
}

Part Part::Mesh(const mesh::Mesh& m) {
  Part p;
  p.kind = PartKind::kMesh;
  p.mesh = std::make_shared<const mesh::MeshQuery>(m);
  return p;
}

double Part::SignedDistance(const Vec3& p) const {
  switch (kind) {
    case PartKind::kBox: {
      const Vec3 q = rot.ApplyInverse(p - centre);
      const Vec3 d{std::fabs(q.x) - half.x, std::fabs(q.y) - half.y, std::fabs(q.z) - half.z};
      const Vec3 out{std::max(d.x, 0.0), std::max(d.y, 0.0), std::max(d.z, 0.0)};
      return Norm(out) + std::min(std::max({d.x, d.y, d.z}), 0.0);
    }
    case PartKind::kCylinder: {
      const Vec3 q = rot.ApplyInverse(p - centre);
      const double dr = std::hypot(q.x, q.y) - radius;
      const double dz = std::fabs(q.z) - half_length;
      return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) + std::min(std::max(dr, dz), 0.0);
    }
    case PartKind::kSphere: return Norm(p - centre) - radius;
    case PartKind::kCapsule: {
      const Vec3 q = rot.ApplyInverse(p - centre);
      const double z = std::clamp(q.z, -half_length, half_length);
      return Norm(q - Vec3{0, 0, z}) - radius;
    }
    case PartKind::kMesh: return mesh->SignedDistance(p);
  }
  return std::numeric_limits<double>::infinity();
}

mesh::Aabb Part::Bounds() const {
  Aabb b = EmptyBox();
  switch (kind) {
    case PartKind::kBox:
      for (const Triangle& t : BoxTriangles(*this)) {
        Grow(b, t.a);
        Grow(b, t.b);
        Grow(b, t.c);
      }
      return b;
    case PartKind::kMesh: return mesh->bounds();
    default: {
      // Conservative: the axis segment grown by the radius (with margin for
      // the circumscribed polyhedra).
      const double r = radius * 1.1 + kPolyhedronToleranceM;
      const Vec3 a = centre + rot.Apply({0, 0, -half_length}), c = centre + rot.Apply({0, 0, half_length});
      for (const Vec3& e : {a, c}) {
        Grow(b, e - Vec3{r, r, r});
        Grow(b, e + Vec3{r, r, r});
      }
      return b;
    }
  }
}

double Part::SurfaceArea() const {
  switch (kind) {
    case PartKind::kBox: return 8 * (half.x * half.y + half.y * half.z + half.z * half.x);
    case PartKind::kCylinder: return 2 * kPi * radius * (radius + 2 * half_length);
    case PartKind::kSphere: return 4 * kPi * radius * radius;
    case PartKind::kCapsule: return 4 * kPi * radius * radius + 4 * kPi * radius * half_length;
    case PartKind::kMesh: {
      double a = 0;
      for (const Triangle& t : mesh->triangles()) a += 0.5 * Norm(Cross(t.b - t.a, t.c - t.a));
      return a;
    }
  }
  return 0;
}

void LinkGeometry::Add(Part part) {
  double scale = 1.0;
  std::vector<Triangle> outer;
  switch (part.kind) {
    case PartKind::kBox: outer = BoxTriangles(part); break;
    case PartKind::kCylinder:
      outer = PrismTriangles(part.rot, part.centre, part.radius, part.half_length, scale);
      break;
    case PartKind::kSphere: outer = BallTriangles(part.centre, part.radius, scale); break;
    case PartKind::kCapsule: {
      double s1 = 1, s2 = 1;
      if (part.half_length > 0) outer = PrismTriangles(part.rot, part.centre, part.radius, part.half_length, s1);
      for (const double z : {-part.half_length, part.half_length}) {
        const auto ball = BallTriangles(part.centre + part.rot.Apply({0, 0, z}), part.radius, s2);
        outer.insert(outer.end(), ball.begin(), ball.end());
      }
      scale = std::max(s1, s2);
      break;
    }
    case PartKind::kMesh: outer = part.mesh->triangles(); break;
  }
  parts_.push_back(std::move(part));
  outer_.push_back(std::move(outer));
  outer_radius_scale_.push_back(scale);
}

double LinkGeometry::Distance(const Vec3& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const Part& part : parts_) d = std::min(d, std::max(0.0, part.SignedDistance(p)));
  return d;
}

double LinkGeometry::Depth(const Vec3& p) const {
  double depth = 0;
  for (const Part& part : parts_) depth = std::max(depth, -part.SignedDistance(p));
  return depth;
}

mesh::Aabb LinkGeometry::Bounds() const {
  Aabb b = EmptyBox();
  for (const auto& poly : outer_) {
    for (const Triangle& t : poly) {
      Grow(b, t.a);
      Grow(b, t.b);
      Grow(b, t.c);
    }
  }
  return b;
}

bool LinkGeometry::MaybeInsideOuter(const Vec3& p) const {
  constexpr double kEps = 1e-9;
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    const Part& part = parts_[i];
    const double s = outer_radius_scale_[i];
    switch (part.kind) {
      case PartKind::kBox:
        if (part.SignedDistance(p) <= kEps) return true;
        break;
      case PartKind::kCylinder: {
        const Vec3 q = part.rot.ApplyInverse(p - part.centre);
        if (std::hypot(q.x, q.y) <= part.radius * s + kEps && std::fabs(q.z) <= part.half_length + kEps) return true;
        break;
      }
      case PartKind::kSphere:
        if (Norm(p - part.centre) <= part.radius * s + kEps) return true;
        break;
      case PartKind::kCapsule: {
        const Vec3 q = part.rot.ApplyInverse(p - part.centre);
        const double z = std::clamp(q.z, -part.half_length, part.half_length);
        if (Norm(q - Vec3{0, 0, z}) <= part.radius * s + kEps) return true;
        break;
      }
      case PartKind::kMesh:
        if (part.mesh->SignedDistance(p) <= kEps) return true;
        break;
    }
  }
  return false;
}

std::vector<Vec3> LinkGeometry::SampleSurface(double spacing) const {
  std::vector<Vec3> out;
  for (const Part& part : parts_) {
    switch (part.kind) {
      case PartKind::kBox: {
        const double h[3] = {part.half.x, part.half.y, part.half.z};
        for (int axis = 0; axis < 3; ++axis) {
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          const int nu = Steps(2 * h[u], spacing), nv = Steps(2 * h[v], spacing);
          for (const double side : {-1.0, 1.0}) {
            for (int i = 0; i <= nu; ++i) {
              for (int j = 0; j <= nv; ++j) {
                double c[3];
                c[axis] = side * h[axis];
                c[u] = -h[u] + 2 * h[u] * i / nu;
                c[v] = -h[v] + 2 * h[v] * j / nv;
                out.push_back(part.rot.Apply({c[0], c[1], c[2]}) + part.centre);
              }
            }
          }
        }
        break;
      }
      case PartKind::kCylinder:
        SampleSide(part.rot, part.centre, part.radius, part.half_length, spacing, out);
        SampleDisc(part.rot, part.centre, part.radius, -part.half_length, spacing, out);
        SampleDisc(part.rot, part.centre, part.radius, part.half_length, spacing, out);
        break;
      case PartKind::kSphere: SampleBall(Rot3{}, part.centre, part.radius, spacing, 0, out); break;
      case PartKind::kCapsule:
        if (part.half_length > 0) SampleSide(part.rot, part.centre, part.radius, part.half_length, spacing, out);
        SampleBall(part.rot, part.centre + part.rot.Apply({0, 0, part.half_length}), part.radius, spacing, 1, out);
        SampleBall(part.rot, part.centre + part.rot.Apply({0, 0, -part.half_length}), part.radius, spacing, -1, out);
        break;
      case PartKind::kMesh:
        for (const Triangle& t : part.mesh->triangles()) {
          const double longest = std::max({Norm(t.b - t.a), Norm(t.c - t.b), Norm(t.a - t.c)});
          const int n = Steps(longest, spacing);
          for (int i = 0; i <= n; ++i) {
            for (int j = 0; i + j <= n; ++j) {
              out.push_back(t.a + (t.b - t.a) * (double(i) / n) + (t.c - t.a) * (double(j) / n));
            }
          }
        }
        break;
    }
  }
  return out;
}

}  // namespace tools::machine
