#include "tools/common/mesh_geometry.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <tuple>

#include "tools/common/mesh_internal.hpp"
#include "tools/common/rotation.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::mesh {
namespace {

using detail::ClosestWithFeature;
using detail::EmptyBox;
using detail::FormatPoint;
using detail::Grow;

// Exact-coordinate vertex welding for the closedness check.
struct Welded {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> tris;
};

Welded Weld(const std::vector<Triangle>& triangles) {
  Welded w;
  std::map<std::tuple<double, double, double>, std::uint32_t> index;
  auto id = [&](const Vec3& v) {
    const auto key = std::make_tuple(v.x, v.y, v.z);
    const auto it = index.find(key);
    if (it != index.end()) return it->second;
    const auto i = static_cast<std::uint32_t>(w.vertices.size());
    index.emplace(key, i);
    w.vertices.push_back(v);
    return i;
  };
  w.tris.reserve(triangles.size());
  for (const Triangle& t : triangles) w.tris.push_back({id(t.a), id(t.b), id(t.c)});
  return w;
}

Vec3 ClosestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b, double& t_out) {
  const Vec3 ab = b - a;
  const double l2 = Dot(ab, ab);
  double t = l2 > 0 ? Dot(p - a, ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  t_out = t;
  return a + ab * t;
}

}  // namespace

namespace detail {

// Ericson, Real-Time Collision Detection §5.1.5, with the Voronoi region of
// the answer.
Vec3 ClosestWithFeature(const Vec3& p, const Triangle& tri, int& feature) {
  const Vec3 a = tri.a, b = tri.b, c = tri.c;
  const Vec3 ab = b - a, ac = c - a;
  const Vec3 n = Cross(ab, ac);
  const double n2 = Dot(n, n);
  const double scale2 = Dot(ab, ab) * Dot(ac, ac);
  if (!(n2 > 1e-24 * scale2) || n2 == 0) {
    // Degenerate: the nearest of the three edges.
    double t0, t1, t2;
    const Vec3 q0 = ClosestOnSegment(p, a, b, t0);
    const Vec3 q1 = ClosestOnSegment(p, b, c, t1);
    const Vec3 q2 = ClosestOnSegment(p, c, a, t2);
    const double d0 = Dot(p - q0, p - q0), d1 = Dot(p - q1, p - q1), d2 = Dot(p - q2, p - q2);
    if (d0 <= d1 && d0 <= d2) {
      feature = t0 <= 0 ? kVertA : t0 >= 1 ? kVertB : kEdgeAb;
      return q0;
    }
    if (d1 <= d2) {
      feature = t1 <= 0 ? kVertB : t1 >= 1 ? kVertC : kEdgeBc;
      return q1;
    }
    feature = t2 <= 0 ? kVertC : t2 >= 1 ? kVertA : kEdgeCa;
    return q2;
  }
  const Vec3 ap = p - a;
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    feature = kVertA;
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    feature = kVertB;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    feature = kEdgeAb;
    return a + ab * (d1 / (d1 - d3));
  }
  const Vec3 cp = p - c;
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    feature = kVertC;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    feature = kEdgeCa;
    return a + ac * (d2 / (d2 - d6));
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    feature = kEdgeBc;
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = 1.0 / (va + vb + vc);
  feature = kFace;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace detail

void RequireClosed(const Mesh& mesh, const std::string& what) {
  if (mesh.triangles.empty()) throw ToolError(mesh.source, what, "mesh has no triangles; a closed solid is required");
  const Welded w = Weld(mesh.triangles);
  // Directed edge -> the triangle that uses it. Each must appear once, and
  // its reverse once: two triangles per edge, oppositely oriented.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> edges;
  for (std::size_t t = 0; t < w.tris.size(); ++t) {
    const auto& v = w.tris[t];
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) {
      throw ToolError(mesh.source, what,
                      "triangle " + std::to_string(t) + " repeats a vertex " +
                          FormatPoint(w.vertices[v[0] == v[1] || v[0] == v[2] ? v[0] : v[1]]) +
                          "; a closed solid needs proper triangles");
    }
    for (std::size_t k = 0; k < 3; ++k) {
      const auto e = std::make_pair(v[k], v[(k + 1) % 3]);
      const auto [it, fresh] = edges.emplace(e, t);
      if (!fresh) {
        throw ToolError(mesh.source, what,
                        "mesh is not a consistently oriented closed solid: triangles " + std::to_string(it->second) +
                            " and " + std::to_string(t) + " both use the edge " + FormatPoint(w.vertices[e.first]) +
                            " -> " + FormatPoint(w.vertices[e.second]) + " in the same direction");
      }
    }
  }
  for (const auto& [e, t] : edges) {
    if (edges.find({e.second, e.first}) == edges.end()) {
      throw ToolError(mesh.source, what,
                      "mesh is not closed: the edge " + FormatPoint(w.vertices[e.first]) + " -> " +
                          FormatPoint(w.vertices[e.second]) + " of triangle " + std::to_string(t) +
                          " has no neighbouring triangle (a hole or a crack)");
    }
  }
}

double SignedVolume(const Mesh& mesh) {
  double v = 0;
  for (const Triangle& t : mesh.triangles) v += Dot(t.a, Cross(t.b, t.c));
  return v / 6.0;
}

Aabb Bounds(const Mesh& mesh) {
  if (mesh.triangles.empty()) return {};
  Aabb box = EmptyBox();
  for (const Triangle& t : mesh.triangles) {
    Grow(box, t.a);
    Grow(box, t.b);
    Grow(box, t.c);
  }
  return box;
}

Vec3 ClosestPointOnTriangle(const Vec3& p, const Triangle& t) {
  int feature = 0;
  return ClosestWithFeature(p, t, feature);
}

double PointTriangleDistance(const Vec3& p, const Triangle& t) { return Norm(p - ClosestPointOnTriangle(p, t)); }

Mesh Transformed(const Mesh& mesh, const Vec3& rpy_rad, const Vec3& translation_m) {
  const Rot3 rot = Rot3::FromRpy(rpy_rad);
  Mesh out;
  out.source = mesh.source;
  out.triangles.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) {
    out.triangles.push_back(
        {rot.Apply(t.a) + translation_m, rot.Apply(t.b) + translation_m, rot.Apply(t.c) + translation_m});
  }
  return out;
}

}  // namespace tools::mesh
