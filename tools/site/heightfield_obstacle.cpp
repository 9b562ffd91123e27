// ESRI heightfields as site obstacles: solid from a bottom level up to the
// triangulated surface.
#include "tools/site/obstacles.hpp"

#include <cmath>

#include "tools/site/obstacle_common.hpp"

namespace tools::site {
namespace {

using detail::Fmt;
using detail::Quoted;

class HeightfieldObstacle final : public Obstacle {
 public:
  HeightfieldObstacle(HeightGrid grid, double bottom) : grid_(std::move(grid)), bottom_(bottom) {
    bvh_ = geo::TriangleBvh(BoundaryTriangles());
    top_ = grid_.MaxHeight();
  }
  ObstacleKind Kind() const override { return ObstacleKind::kHeightfield; }
  std::string Describe() const override {
    return "heightfield" + Quoted(name()) + ": " + std::to_string(grid_.cols) + " x " + std::to_string(grid_.rows) +
           " samples at " + Fmt(grid_.cell) + " m, solid from z = " + Fmt(bottom_) + " m up to the surface";
  }
  Probe Query(const Vec3& p, double cap) const override {
    // The boundary (top surface, side walls, bottom) is exactly the
    // triangles in the BVH, so the nearest one gives the exact distance
    // outside and the exact depth inside.
    const auto n = bvh_.Query(p, cap);
    const double d = n.found ? std::sqrt(n.distance_sq) : cap;
    if (Inside(p)) return {0, d};
    return {d, 0};
  }
  double CubeDistanceBelow(const Vec3& centre, double half, double cap) const override {
    return detail::CubeGapToBoundary(*this, bvh_, 0, centre, half, cap);
  }
  bool Inside(const Vec3& p) const override {
    return p.x >= grid_.x0 && p.x <= grid_.XMax() && p.y >= grid_.y0 && p.y <= grid_.YMax() && p.z >= bottom_ &&
           p.z <= grid_.Height(p.x, p.y);
  }
  mesh::Aabb Bounds() const override { return {{grid_.x0, grid_.y0, bottom_}, {grid_.XMax(), grid_.YMax(), top_}}; }
  std::vector<mesh::Triangle> Triangulate() const override { return bvh_.triangles(); }

 private:
  std::vector<mesh::Triangle> BoundaryTriangles() const {
    std::vector<mesh::Triangle> t;
    const auto& g = grid_;
    auto top = [&g](std::size_t c, std::size_t r) {
      return Vec3{g.x0 + static_cast<double>(c) * g.cell, g.y0 + static_cast<double>(r) * g.cell, g.Sample(c, r)};
    };
    auto low = [this](Vec3 v) { return Vec3{v.x, v.y, bottom_}; };
    for (std::size_t r = 0; r + 1 < g.rows; ++r) {
      for (std::size_t c = 0; c + 1 < g.cols; ++c) {
        const Vec3 sw = top(c, r), se = top(c + 1, r), ne = top(c + 1, r + 1), nw = top(c, r + 1);
        t.push_back({sw, se, ne});  // the same diagonal as HeightGrid::Height
        t.push_back({sw, ne, nw});
      }
    }
    auto wall = [&](Vec3 a, Vec3 b) {  // vertical quad below the edge a-b
      t.push_back({a, low(a), low(b)});
      t.push_back({a, low(b), b});
    };
    for (std::size_t c = 0; c + 1 < g.cols; ++c) {
      wall(top(c + 1, 0), top(c, 0));
      wall(top(c, g.rows - 1), top(c + 1, g.rows - 1));
    }
    for (std::size_t r = 0; r + 1 < g.rows; ++r) {
      wall(top(0, r), top(0, r + 1));
      wall(top(g.cols - 1, r + 1), top(g.cols - 1, r));
    }
    const Vec3 b00{g.x0, g.y0, bottom_}, b10{g.XMax(), g.y0, bottom_}, b11{g.XMax(), g.YMax(), bottom_},
        b01{g.x0, g.YMax(), bottom_};
    t.push_back({b00, b11, b10});
    t.push_back({b00, b01, b11});
    return t;
  }

  HeightGrid grid_;
  double bottom_;
  double top_ = 0;
  geo::TriangleBvh bvh_;
};

}  // namespace

std::unique_ptr<Obstacle> MakeHeightfield(HeightGrid grid, double bottom) {
  return std::make_unique<HeightfieldObstacle>(std::move(grid), bottom);
}

}  // namespace tools::site
