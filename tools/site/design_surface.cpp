// The design surface stencil: the solid below a TIN (a LandXML surface),
// so the bucket digs down to the design and slides on it.
//
// The solid is the union over faces of the prism {(x, y) in the face's
// footprint, bottom <= z <= the face's plane}. Its boundary lies within the
// faces, the bottom and the walls under every edge that is not shared by
// two faces on opposite sides of it; the nearest of those triangles gives
// the exact distance outside (every one of them lies in the solid), even for
// a TIN whose faces overlap in plan.
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "tools/site/obstacle_common.hpp"
#include "tools/site/obstacles.hpp"

namespace tools::site {
namespace {

using detail::Fmt;
using detail::Quoted;
using detail::SoilMax;

// Faces in plan, counter-clockwise, with their planes, bucketed in a grid
// for point location.
class PlanIndex {
 public:
  PlanIndex() = default;
  explicit PlanIndex(std::vector<mesh::Triangle> faces) : faces_(std::move(faces)) {
    box_ = geo::EmptyAabb();
    for (const auto& f : faces_) {
      geo::Grow(box_, f.a);
      geo::Grow(box_, f.b);
      geo::Grow(box_, f.c);
    }
    const double w = std::max(box_.max.x - box_.min.x, 1e-9), h = std::max(box_.max.y - box_.min.y, 1e-9);
    // About one cell a face; coarser while large faces would fill too many
    // cells (faces spanning the whole plan would otherwise cost n² entries).
    double cells = std::clamp(static_cast<double>(faces_.size()), 1.0, 4.0e6);
    while (true) {
      cell_ = std::max(std::sqrt(w * h / cells), 1e-6);
      nx_ = static_cast<std::size_t>(std::min(w / cell_, 4.0e6)) + 1;
      ny_ = static_cast<std::size_t>(std::min(h / cell_, 4.0e6)) + 1;
      if (cells <= 1 || Entries() <= 16 * faces_.size() + 1024) break;
      cells /= 4;
    }
    std::vector<std::vector<std::uint32_t>> buckets(nx_ * ny_);
    for (std::uint32_t i = 0; i < faces_.size(); ++i) {
      const auto& f = faces_[i];
      const auto [x0, y0] = CellOf(geo::Min3(f.a.x, f.b.x, f.c.x), geo::Min3(f.a.y, f.b.y, f.c.y));
      const auto [x1, y1] = CellOf(geo::Max3(f.a.x, f.b.x, f.c.x), geo::Max3(f.a.y, f.b.y, f.c.y));
      for (std::size_t y = y0; y <= y1; ++y)
        for (std::size_t x = x0; x <= x1; ++x) buckets[y * nx_ + x].push_back(i);
    }
    start_.assign(buckets.size() + 1, 0);
    for (std::size_t b = 0; b < buckets.size(); ++b) {
      start_[b + 1] = start_[b] + static_cast<std::uint32_t>(buckets[b].size());
      items_.insert(items_.end(), buckets[b].begin(), buckets[b].end());
    }
  }
  // The highest face plane over (x, y), or false outside the footprint.
  // Edges count as inside, with a margin of 1e-9 of the edge length, so
  // rounding never lets a point fall between two faces.
  bool SurfaceAt(double x, double y, double& z) const {
    if (faces_.empty() || x < box_.min.x || x > box_.max.x || y < box_.min.y || y > box_.max.y) return false;
    const auto [cx, cy] = CellOf(x, y);
    bool found = false;
    const std::size_t b = cy * nx_ + cx;
    for (std::uint32_t k = start_[b]; k < start_[b + 1]; ++k) {
      const auto& f = faces_[items_[k]];
      const double e0 = Edge(f.a, f.b, x, y), e1 = Edge(f.b, f.c, x, y), e2 = Edge(f.c, f.a, x, y);
      const double area = Edge(f.a, f.b, f.c.x, f.c.y);
      if (e0 < -1e-9 * Len(f.a, f.b) || e1 < -1e-9 * Len(f.b, f.c) || e2 < -1e-9 * Len(f.c, f.a)) continue;
      const double h = (e1 * f.a.z + e2 * f.b.z + e0 * f.c.z) / area;  // barycentric
      z = found ? std::max(z, h) : h;
      found = true;
    }
    return found;
  }
  const mesh::Aabb& box() const { return box_; }

 private:
  // Bucket entries the current cell size would need.
  std::size_t Entries() const {
    std::size_t n = 0;
    for (const auto& f : faces_) {
      const auto [x0, y0] = CellOf(geo::Min3(f.a.x, f.b.x, f.c.x), geo::Min3(f.a.y, f.b.y, f.c.y));
      const auto [x1, y1] = CellOf(geo::Max3(f.a.x, f.b.x, f.c.x), geo::Max3(f.a.y, f.b.y, f.c.y));
      n += (x1 - x0 + 1) * (y1 - y0 + 1);
    }
    return n;
  }

  // Twice the signed area of (a, b, p) in plan: >= 0 left of a->b.
  static double Edge(const Vec3& a, const Vec3& b, double x, double y) {
    return (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
  }
  static double Len(const Vec3& a, const Vec3& b) { return std::hypot(b.x - a.x, b.y - a.y); }
  std::pair<std::size_t, std::size_t> CellOf(double x, double y) const {
    const double u = std::clamp((x - box_.min.x) / cell_, 0.0, static_cast<double>(nx_ - 1));
    const double v = std::clamp((y - box_.min.y) / cell_, 0.0, static_cast<double>(ny_ - 1));
    return {static_cast<std::size_t>(u), static_cast<std::size_t>(v)};
  }

  std::vector<mesh::Triangle> faces_;
  mesh::Aabb box_{};
  double cell_ = 1;
  std::size_t nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_, items_;
};

class DesignSurface final : public Obstacle {
 public:
  DesignSurface(const Tin& tin, double thickness) {
    double lowest = tin.vertices.empty() ? 0 : tin.vertices[0].z;
    for (const auto& v : tin.vertices) {
      lowest = std::min(lowest, v.z);
      top_ = std::max(top_, v.z);
    }
    bottom_ = lowest - thickness;
    lowest_ = lowest;
    std::vector<mesh::Triangle> plan;
    std::vector<std::array<std::uint32_t, 3>> ccw;
    for (auto f : tin.faces) {
      const Vec3 &a = tin.vertices[f[0]], &b = tin.vertices[f[1]], &c = tin.vertices[f[2]];
      const double area2 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      if (!(std::fabs(area2) > 0)) continue;  // vertical or degenerate: no footprint, no solid
      if (area2 < 0) std::swap(f[1], f[2]);
      ccw.push_back(f);
      plan.push_back({tin.vertices[f[0]], tin.vertices[f[1]], tin.vertices[f[2]]});
    }
    faces_ = plan.size();
    bvh_ = geo::TriangleBvh(Boundary(tin.vertices, ccw));
    index_ = PlanIndex(std::move(plan));
  }
  ObstacleKind Kind() const override { return ObstacleKind::kDesignSurface; }
  std::string Describe() const override {
    return "design surface" + Quoted(name()) + ": " + std::to_string(faces_) + " faces from z = " + Fmt(lowest_) +
           " to " + Fmt(top_) + " m, solid down to z = " + Fmt(bottom_) + " m";
  }
  Probe Query(const Vec3& p, double cap) const override {
    const auto n = bvh_.Query(p, cap);
    const double d = n.found ? std::sqrt(n.distance_sq) : cap;
    if (Inside(p)) return {0, d};
    return {d, 0};
  }
  double CubeDistanceBelow(const Vec3& centre, double half, double cap) const override {
    return detail::CubeGapToBoundary(*this, bvh_, 0, centre, half, cap);
  }
  bool Inside(const Vec3& p) const override {
    double z = 0;
    return p.z >= bottom_ && index_.SurfaceAt(p.x, p.y, z) && p.z <= z;
  }
  mesh::Aabb Bounds() const override {
    const auto& b = index_.box();
    return {{b.min.x, b.min.y, bottom_}, {b.max.x, b.max.y, top_}};
  }
  std::vector<mesh::Triangle> Triangulate() const override { return bvh_.triangles(); }
  bool IsStencil() const override { return true; }
  bool InDigVolume(const Vec3& p, const Soil& soil) const override {
    double z = 0;
    return index_.SurfaceAt(p.x, p.y, z) && p.z > z && p.z <= soil.SurfaceZ(p.x, p.y);
  }
  mesh::Aabb DigBounds(const Soil& soil) const override {
    const auto& b = index_.box();
    return {{b.min.x, b.min.y, lowest_}, {b.max.x, b.max.y, std::max(top_, SoilMax(soil))}};
  }

 private:
  // Faces, bottom, and the walls under every edge not shared by two faces
  // on opposite sides of it.
  std::vector<mesh::Triangle> Boundary(const std::vector<Vec3>& v,
                                       const std::vector<std::array<std::uint32_t, 3>>& faces) const {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;  // how often each directed edge occurs
    for (const auto& f : faces) {
      for (int e = 0; e < 3; ++e)
        ++directed[{f[static_cast<std::size_t>(e)], f[static_cast<std::size_t>((e + 1) % 3)]}];
    }
    std::vector<mesh::Triangle> t;
    auto low = [this](const Vec3& a) { return Vec3{a.x, a.y, bottom_}; };
    for (const auto& f : faces) {
      const Vec3 &a = v[f[0]], &b = v[f[1]], &c = v[f[2]];
      t.push_back({a, b, c});
      t.push_back({low(a), low(c), low(b)});
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t i = f[static_cast<std::size_t>(e)], j = f[static_cast<std::size_t>((e + 1) % 3)];
        const auto back = directed.find({j, i});
        const bool interior = directed[{i, j}] == 1 && back != directed.end() && back->second == 1;
        if (interior) continue;
        t.push_back({v[i], low(v[i]), low(v[j])});  // outward for a counter-clockwise face
        t.push_back({v[i], low(v[j]), v[j]});
      }
    }
    return t;
  }

  double bottom_ = 0, lowest_ = 0, top_ = -1e300;
  std::size_t faces_ = 0;
  geo::TriangleBvh bvh_;
  PlanIndex index_;
};

}  // namespace

std::unique_ptr<Obstacle> MakeDesignSurface(const Tin& tin, double thickness_m) {
  return std::make_unique<DesignSurface>(tin, thickness_m);
}

}  // namespace tools::site
