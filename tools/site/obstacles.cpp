#include "tools/site/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "tools/common/tool_error.hpp"

namespace tools::site {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

std::string Fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string FmtVec(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

std::string Quoted(const std::string& name) { return name.empty() ? std::string() : " \"" + name + "\""; }

mesh::Aabb PosedBoxBounds(const Pose& pose, const Vec3& lo, const Vec3& hi) {
  mesh::Aabb b = geo::EmptyAabb();
  for (int i = 0; i < 8; ++i) {
    geo::Grow(b, pose.ToWorld({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}));
  }
  return b;
}

// The triangulated surface through grid samples: each cell split along
// its south-west to north-east diagonal; clamped to the edges outside.
template <typename SampleFn>
double InterpolateGrid(SampleFn sample, std::size_t cols, std::size_t rows, double x0, double y0, double cell, double x,
                       double y) {
  if (cols < 2 || rows < 2) return sample(0, 0);
  const double u = std::clamp((x - x0) / cell, 0.0, static_cast<double>(cols - 1));
  const double v = std::clamp((y - y0) / cell, 0.0, static_cast<double>(rows - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(u), cols - 2);
  const std::size_t j = std::min(static_cast<std::size_t>(v), rows - 2);
  const double fu = u - static_cast<double>(i), fv = v - static_cast<double>(j);
  const double h00 = sample(i, j), h10 = sample(i + 1, j), h11 = sample(i + 1, j + 1), h01 = sample(i, j + 1);
  if (fu >= fv) return h00 + fu * (h10 - h00) + fv * (h11 - h10);
  return h00 + fv * (h01 - h00) + fu * (h11 - h01);
}

double SoilMax(const Soil& soil) {
  if (soil.heights_m.empty()) return soil.surface_z_m;
  return *std::max_element(soil.heights_m.begin(), soil.heights_m.end());
}

// ------------------------------------------------------------------ box

class BoxObstacle final : public Obstacle {
 public:
  BoxObstacle(const Pose& pose, const Vec3& size) : pose_(pose), half_(size * 0.5) {}
  ObstacleKind Kind() const override { return ObstacleKind::kBox; }
  std::string Describe() const override {
    return "box" + Quoted(name()) + ": " + Fmt(2 * half_.x) + " x " + Fmt(2 * half_.y) + " x " + Fmt(2 * half_.z) +
           " m at " + FmtVec(pose_.translation_m);
  }
  Probe Query(const Vec3& p, double cap) const override {
    const geo::BoxProbe b = geo::ProbeCentredBox(pose_.ToLocal(p), half_);
    return {std::min(b.distance, cap), b.depth};
  }
  bool Inside(const Vec3& p) const override {
    const Vec3 l = pose_.ToLocal(p);
    return std::fabs(l.x) <= half_.x && std::fabs(l.y) <= half_.y && std::fabs(l.z) <= half_.z;
  }
  mesh::Aabb Bounds() const override { return PosedBoxBounds(pose_, half_ * -1.0, half_); }
  std::vector<mesh::Triangle> Triangulate() const override {
    std::vector<mesh::Triangle> t;
    geo::AppendBoxTriangles(
        half_ * -1.0, half_, [this](const Vec3& v) { return pose_.ToWorld(v); }, t);
    return t;
  }
  std::vector<Primitive> Primitives() const override { return {Primitive{Primitive::Shape::kBox, pose_, half_ * 2.0}}; }

 private:
  Pose pose_;
  Vec3 half_;
};

// ------------------------------------------------------------- cylinder

class CylinderObstacle final : public Obstacle {
 public:
  CylinderObstacle(const Pose& pose, double radius, double length)
      : pose_(pose), radius_(radius), half_length_(length / 2) {}
  ObstacleKind Kind() const override { return ObstacleKind::kCylinder; }
  std::string Describe() const override {
    return "cylinder" + Quoted(name()) + ": radius " + Fmt(radius_) + " m, length " + Fmt(2 * half_length_) + " m at " +
           FmtVec(pose_.translation_m);
  }
  Probe Query(const Vec3& p, double cap) const override {
    // The solid is a disc times an interval: the distance is the norm of
    // the radial and axial excesses, exactly.
    const Vec3 l = pose_.ToLocal(p);
    const double radial = std::hypot(l.x, l.y) - radius_;
    const double axial = std::fabs(l.z) - half_length_;
    const double orr = std::max(radial, 0.0), oa = std::max(axial, 0.0);
    return {std::min(cap, std::sqrt(orr * orr + oa * oa)), std::max(0.0, -std::max(radial, axial))};
  }
  bool Inside(const Vec3& p) const override {
    const Vec3 l = pose_.ToLocal(p);
    return std::hypot(l.x, l.y) <= radius_ && std::fabs(l.z) <= half_length_;
  }
  mesh::Aabb Bounds() const override {
    return PosedBoxBounds(pose_, {-radius_, -radius_, -half_length_}, {radius_, radius_, half_length_});
  }
  std::vector<mesh::Triangle> Triangulate() const override {
    // A circumscribed prism, so the picture never shows less than the solid.
    constexpr int kSides = 32;
    const double r = radius_ / std::cos(kPi / kSides);
    std::vector<mesh::Triangle> t;
    const Vec3 top = pose_.ToWorld({0, 0, half_length_}), bottom = pose_.ToWorld({0, 0, -half_length_});
    for (int i = 0; i < kSides; ++i) {
      const double a0 = 2 * kPi * i / kSides, a1 = 2 * kPi * (i + 1) / kSides;
      const Vec3 p0{r * std::cos(a0), r * std::sin(a0), 0}, p1{r * std::cos(a1), r * std::sin(a1), 0};
      const Vec3 b0 = pose_.ToWorld(p0 + Vec3{0, 0, -half_length_}), b1 = pose_.ToWorld(p1 + Vec3{0, 0, -half_length_});
      const Vec3 t0 = pose_.ToWorld(p0 + Vec3{0, 0, half_length_}), t1 = pose_.ToWorld(p1 + Vec3{0, 0, half_length_});
      t.push_back({b0, b1, t1});
      t.push_back({b0, t1, t0});
      t.push_back({top, t0, t1});
      t.push_back({bottom, b1, b0});
    }
    return t;
  }
  std::vector<Primitive> Primitives() const override {
    return {Primitive{Primitive::Shape::kCylinder, pose_, {radius_, radius_, 2 * half_length_}}};
  }

 private:
  Pose pose_;
  double radius_;
  double half_length_;
};

// ----------------------------------------------------------------- mesh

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

// ---------------------------------------------------------- heightfield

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

// ---------------------------------------------------------- point cloud

class PointCloudObstacle final : public Obstacle {
 public:
  PointCloudObstacle(std::vector<Vec3> points, double radius) : tree_(std::move(points)), radius_(radius) {}
  ObstacleKind Kind() const override { return ObstacleKind::kPointCloud; }
  std::string Describe() const override {
    return "point cloud" + Quoted(name()) + ": " + std::to_string(tree_.points().size()) + " points, radius " +
           Fmt(radius_) + " m";
  }
  Probe Query(const Vec3& p, double cap) const override {
    const double nn = std::sqrt(tree_.NearestSq(p, cap + radius_));
    return {std::min(cap, std::max(0.0, nn - radius_)), std::max(0.0, radius_ - nn)};
  }
  bool Inside(const Vec3& p) const override { return tree_.NearestSq(p, radius_ * 2 + 1) <= radius_ * radius_; }
  mesh::Aabb Bounds() const override {
    mesh::Aabb b = tree_.bounds();
    const Vec3 r{radius_, radius_, radius_};
    return {b.min - r, b.max + r};
  }
  std::vector<mesh::Triangle> Triangulate() const override {
    // A small octahedron per point: enough to see the cloud.
    const double r = std::max(radius_, 0.01);
    std::vector<mesh::Triangle> t;
    t.reserve(tree_.points().size() * 8);
    const Vec3 ax[6] = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r}};
    for (const auto& p : tree_.points()) {
      for (int sx = 0; sx < 2; ++sx)
        for (int sy = 2; sy < 4; ++sy)
          for (int sz = 4; sz < 6; ++sz) {
            const bool flip = ((sx + sy + sz) % 2) == 1;
            const Vec3 a = p + ax[sx], b = p + ax[sy], c = p + ax[sz];
            t.push_back(flip ? mesh::Triangle{a, c, b} : mesh::Triangle{a, b, c});
          }
    }
    return t;
  }

 private:
  geo::PointKdTree tree_;
  double radius_;
};

// -------------------------------------------------------------- stencils

struct LocalBox {
  Vec3 lo, hi;
};

// Corner and trench stencils: unions of slabs behind each surface.
class SlabStencil final : public Obstacle {
 public:
  SlabStencil(ObstacleKind kind, const Pose& pose, std::vector<LocalBox> parts, LocalBox dig, std::string params)
      : kind_(kind), pose_(pose), parts_(std::move(parts)), dig_(dig), params_(std::move(params)) {}
  ObstacleKind Kind() const override { return kind_; }
  std::string Describe() const override {
    return std::string(ObstacleKindName(kind_)) + " stencil" + Quoted(name()) + ": " + params_ + " at " +
           FmtVec(pose_.translation_m);
  }
  Probe Query(const Vec3& p, double cap) const override {
    // Distance to a union is the min over its parts; the deepest part is a
    // lower bound on the union's depth.
    const Vec3 l = pose_.ToLocal(p);
    Probe r{kInf, 0};
    for (const auto& b : parts_) {
      const geo::BoxProbe q = geo::ProbeCentredBox(l - (b.lo + b.hi) * 0.5, (b.hi - b.lo) * 0.5);
      r.distance_m = std::min(r.distance_m, q.distance);
      r.depth_m = std::max(r.depth_m, q.depth);
    }
    r.distance_m = std::min(r.distance_m, cap);
    return r;
  }
  bool Inside(const Vec3& p) const override {
    const Vec3 l = pose_.ToLocal(p);
    for (const auto& b : parts_) {
      if (l.x >= b.lo.x && l.x <= b.hi.x && l.y >= b.lo.y && l.y <= b.hi.y && l.z >= b.lo.z && l.z <= b.hi.z) {
        return true;
      }
    }
    return false;
  }
  mesh::Aabb Bounds() const override {
    mesh::Aabb b = geo::EmptyAabb();
    for (const auto& part : parts_) geo::Grow(b, PosedBoxBounds(pose_, part.lo, part.hi));
    return b;
  }
  std::vector<mesh::Triangle> Triangulate() const override {
    std::vector<mesh::Triangle> t;
    for (const auto& b : parts_) {
      geo::AppendBoxTriangles(
          b.lo, b.hi, [this](const Vec3& v) { return pose_.ToWorld(v); }, t);
    }
    return t;
  }
  std::vector<Primitive> Primitives() const override {
    std::vector<Primitive> out;
    for (const auto& b : parts_) {
      Primitive prim{Primitive::Shape::kBox, pose_, b.hi - b.lo};
      prim.pose.translation_m = pose_.ToWorld((b.lo + b.hi) * 0.5);
      out.push_back(prim);
    }
    return out;
  }
  bool IsStencil() const override { return true; }
  bool InDigVolume(const Vec3& p, const Soil& soil) const override {
    const Vec3 l = pose_.ToLocal(p);
    return l.x >= dig_.lo.x && l.x <= dig_.hi.x && l.y >= dig_.lo.y && l.y <= dig_.hi.y && l.z >= dig_.lo.z &&
           p.z <= soil.SurfaceZ(p.x, p.y) && !Inside(p);
  }
  mesh::Aabb DigBounds(const Soil& soil) const override {
    mesh::Aabb b = PosedBoxBounds(pose_, dig_.lo, {dig_.hi.x, dig_.hi.y, dig_.lo.z});
    b.max.z = std::max(b.max.z, SoilMax(soil));
    return b;
  }

 private:
  ObstacleKind kind_;
  Pose pose_;
  std::vector<LocalBox> parts_;
  LocalBox dig_;  // z: only the floor level (lo.z) is used; the top is the soil
  std::string params_;
};

// Wave stencil: an undulating floor z = f(x), extruded along local y. The
// solid R x [-w/2, w/2] is a product, so its distance is the hypot of the
// (x, z) distance to R and the y excess. The (x, z) distance uses a fine
// polyline of f minus its chord sag: a lower bound, never over.
class WaveStencil final : public Obstacle {
 public:
  WaveStencil(const Pose& pose, const WaveParams& p) : pose_(pose), p_(p) {
    sag_ = WaveSagBoundM(p);
    segments_ = SegmentCount(p);
    step_ = p.length_m / static_cast<double>(segments_);
    bottom_ = -p.depth_m - p.amplitude_m - p.thickness_m;
    poly_.resize(segments_ + 1);
    for (std::size_t i = 0; i <= segments_; ++i) poly_[i] = Floor(static_cast<double>(i) * step_);
    for (std::size_t b = 0; b * kBlock < segments_; ++b) {
      const auto first = poly_.begin() + static_cast<std::ptrdiff_t>(b * kBlock);
      const auto last = poly_.begin() + static_cast<std::ptrdiff_t>(std::min(segments_, (b + 1) * kBlock)) + 1;
      block_zmin_.push_back(*std::min_element(first, last));
      block_zmax_.push_back(*std::max_element(first, last));
    }
  }
  static constexpr std::size_t kBlock = 16;  // segments per pruning block
  static std::size_t SegmentCount(const WaveParams& p) {
    const double curvature = p.amplitude_m * std::pow(2 * kPi / p.wavelength_m, 2);
    const double h = curvature > 0 ? std::sqrt(8 * kTargetSagM / curvature) : p.length_m;
    const double n = std::ceil(p.length_m / std::min(h, p.wavelength_m / 16));
    return static_cast<std::size_t>(std::clamp(n, 16.0, 4.0e6));
  }
  static constexpr double kTargetSagM = 2e-4;

  ObstacleKind Kind() const override { return ObstacleKind::kWave; }
  std::string Describe() const override {
    return "wave stencil" + Quoted(name()) + ": length " + Fmt(p_.length_m) + " m, width " + Fmt(p_.width_m) +
           " m, depth " + Fmt(p_.depth_m) + " m, amplitude " + Fmt(p_.amplitude_m) + " m, wavelength " +
           Fmt(p_.wavelength_m) + " m at " + FmtVec(pose_.translation_m);
  }
  double Floor(double x) const {
    return -p_.depth_m + p_.amplitude_m * std::sin(2 * kPi * x / p_.wavelength_m + p_.phase_rad);
  }
  Probe Query(const Vec3& p, double cap) const override {
    const Vec3 l = pose_.ToLocal(p);
    const double dy = std::max(std::fabs(l.y) - p_.width_m / 2, 0.0);
    const bool in_x = l.x >= 0 && l.x <= p_.length_m;
    const bool inside_true = in_x && l.z >= bottom_ && l.z <= Floor(l.x);
    const bool inside_poly = in_x && l.z >= bottom_ && l.z <= PolyAt(l.x);
    const double boundary = BoundaryDistance(l.x, l.z, std::min(cap, 1e9) + sag_);
    const double lower = std::max(0.0, boundary - sag_);
    if (inside_true) {
      if (dy > 0) return {std::min(cap, dy), 0};
      return {0, std::min(lower, p_.width_m / 2 - std::fabs(l.y))};
    }
    const double d2 = inside_poly ? 0.0 : lower;
    return {std::min(cap, std::sqrt(d2 * d2 + dy * dy)), 0};
  }
  bool Inside(const Vec3& p) const override {
    const Vec3 l = pose_.ToLocal(p);
    return std::fabs(l.y) <= p_.width_m / 2 && l.x >= 0 && l.x <= p_.length_m && l.z >= bottom_ && l.z <= Floor(l.x);
  }
  mesh::Aabb Bounds() const override {
    return PosedBoxBounds(pose_, {0, -p_.width_m / 2, bottom_},
                          {p_.length_m, p_.width_m / 2, -p_.depth_m + p_.amplitude_m});
  }
  std::vector<mesh::Triangle> Triangulate() const override {
    const std::size_t n = std::min<std::size_t>(segments_, 512);
    const double w = p_.width_m / 2;
    auto at = [&](std::size_t i, double y, bool top) {
      const double x = p_.length_m * static_cast<double>(i) / static_cast<double>(n);
      return pose_.ToWorld({x, y, top ? Floor(x) : bottom_});
    };
    std::vector<mesh::Triangle> t;
    for (std::size_t i = 0; i < n; ++i) {
      t.push_back({at(i, -w, true), at(i + 1, -w, true), at(i + 1, w, true)});  // top
      t.push_back({at(i, -w, true), at(i + 1, w, true), at(i, w, true)});
      t.push_back({at(i, -w, false), at(i + 1, w, false), at(i + 1, -w, false)});  // bottom
      t.push_back({at(i, -w, false), at(i, w, false), at(i + 1, w, false)});
      t.push_back({at(i, -w, false), at(i + 1, -w, false), at(i + 1, -w, true)});  // side y = -w
      t.push_back({at(i, -w, false), at(i + 1, -w, true), at(i, -w, true)});
      t.push_back({at(i, w, false), at(i + 1, w, true), at(i + 1, w, false)});  // side y = +w
      t.push_back({at(i, w, false), at(i, w, true), at(i + 1, w, true)});
    }
    t.push_back({at(0, -w, false), at(0, -w, true), at(0, w, true)});  // end x = 0
    t.push_back({at(0, -w, false), at(0, w, true), at(0, w, false)});
    t.push_back({at(n, -w, false), at(n, w, true), at(n, -w, true)});  // end x = L
    t.push_back({at(n, -w, false), at(n, w, false), at(n, w, true)});
    return t;
  }
  bool IsStencil() const override { return true; }
  bool InDigVolume(const Vec3& p, const Soil& soil) const override {
    const Vec3 l = pose_.ToLocal(p);
    return std::fabs(l.y) <= p_.width_m / 2 && l.x >= 0 && l.x <= p_.length_m && l.z > Floor(l.x) &&
           p.z <= soil.SurfaceZ(p.x, p.y);
  }
  mesh::Aabb DigBounds(const Soil& soil) const override {
    mesh::Aabb b = PosedBoxBounds(pose_, {0, -p_.width_m / 2, -p_.depth_m - p_.amplitude_m},
                                  {p_.length_m, p_.width_m / 2, -p_.depth_m - p_.amplitude_m});
    b.max.z = std::max(b.max.z, SoilMax(soil));
    return b;
  }

 private:
  double PolyAt(double x) const {
    const double u = std::clamp(x / step_, 0.0, static_cast<double>(segments_));
    const std::size_t i = std::min(static_cast<std::size_t>(u), segments_ - 1);
    const double f = u - static_cast<double>(i);
    return poly_[i] + f * (poly_[i + 1] - poly_[i]);
  }
  static double SegmentDistance(double px, double pz, double ax, double az, double bx, double bz) {
    const double ex = bx - ax, ez = bz - az;
    const double len_sq = ex * ex + ez * ez;
    const double t = len_sq > 0 ? std::clamp(((px - ax) * ex + (pz - az) * ez) / len_sq, 0.0, 1.0) : 0.0;
    return std::hypot(px - (ax + t * ex), pz - (az + t * ez));
  }
  // Distance in (x, z) to the boundary of the polyline polygon, exact when
  // below `cap`, otherwise some value >= cap.
  double BoundaryDistance(double x, double z, double cap) const {
    const double len = p_.length_m;
    double best = SegmentDistance(x, z, 0, bottom_, len, bottom_);
    best = std::min(best, SegmentDistance(x, z, 0, bottom_, 0, poly_[0]));
    best = std::min(best, SegmentDistance(x, z, len, bottom_, len, poly_[segments_]));
    const double xc = std::clamp(x, 0.0, len);
    best = std::min(best, std::hypot(x - xc, z - PolyAt(xc)));
    best = std::min(best, cap);
    // Blocks of segments with their z range give a lower bound each; walk
    // outwards from x and stop once the x gap alone reaches the best.
    const std::size_t blocks = block_zmin_.size();
    const double block_len = step_ * kBlock;
    const double u = std::clamp(x / block_len, 0.0, static_cast<double>(blocks) - 0.5);
    const std::size_t start = std::min(blocks - 1, static_cast<std::size_t>(u));
    auto visit = [&](std::size_t b) {
      const double bx0 = static_cast<double>(b) * block_len, bx1 = std::min(len, bx0 + block_len);
      const double dx = std::max({bx0 - x, 0.0, x - bx1});
      if (dx >= best) return false;
      const double dz = std::max({block_zmin_[b] - z, 0.0, z - block_zmax_[b]});
      if (dx * dx + dz * dz < best * best) {
        const std::size_t i1 = std::min(segments_, (b + 1) * kBlock);
        for (std::size_t i = b * kBlock; i < i1; ++i) {
          best = std::min(best, SegmentDistance(x, z, static_cast<double>(i) * step_, poly_[i],
                                                static_cast<double>(i + 1) * step_, poly_[i + 1]));
        }
      }
      return true;
    };
    for (std::size_t b = start; b < blocks && visit(b); ++b) {
    }
    for (std::size_t b = start; b-- > 0 && visit(b);) {
    }
    return best;
  }

  Pose pose_;
  WaveParams p_;
  double sag_ = 0;
  std::size_t segments_ = 16;
  double step_ = 0;
  double bottom_ = 0;
  std::vector<double> poly_;
  std::vector<double> block_zmin_, block_zmax_;
};

}  // namespace

// ------------------------------------------------------------------ API

Pose Pose::FromRpy(const Vec3& rpy, const Vec3& translation) {
  const double cr = std::cos(rpy.x), sr = std::sin(rpy.x);
  const double cp = std::cos(rpy.y), sp = std::sin(rpy.y);
  const double cy = std::cos(rpy.z), sy = std::sin(rpy.z);
  Pose p;
  p.r[0][0] = cy * cp;
  p.r[0][1] = cy * sp * sr - sy * cr;
  p.r[0][2] = cy * sp * cr + sy * sr;
  p.r[1][0] = sy * cp;
  p.r[1][1] = sy * sp * sr + cy * cr;
  p.r[1][2] = sy * sp * cr - cy * sr;
  p.r[2][0] = -sp;
  p.r[2][1] = cp * sr;
  p.r[2][2] = cp * cr;
  // Exact zeros and ones for the common axis-aligned cases keep faces flat.
  for (auto& row : p.r)
    for (double& v : row) {
      if (std::fabs(v) < 1e-15) v = 0;
      if (std::fabs(v - 1) < 1e-15) v = 1;
      if (std::fabs(v + 1) < 1e-15) v = -1;
    }
  p.translation_m = translation;
  return p;
}

Vec3 Pose::RotateToWorld(const Vec3& v) const {
  return {r[0][0] * v.x + r[0][1] * v.y + r[0][2] * v.z, r[1][0] * v.x + r[1][1] * v.y + r[1][2] * v.z,
          r[2][0] * v.x + r[2][1] * v.y + r[2][2] * v.z};
}

Vec3 Pose::ToWorld(const Vec3& local) const { return RotateToWorld(local) + translation_m; }

Vec3 Pose::ToLocal(const Vec3& world) const {
  const Vec3 d = world - translation_m;
  return {r[0][0] * d.x + r[1][0] * d.y + r[2][0] * d.z, r[0][1] * d.x + r[1][1] * d.y + r[2][1] * d.z,
          r[0][2] * d.x + r[1][2] * d.y + r[2][2] * d.z};
}

const char* ObstacleKindName(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::kBox: return "box";
    case ObstacleKind::kCylinder: return "cylinder";
    case ObstacleKind::kMesh: return "mesh";
    case ObstacleKind::kHeightfield: return "heightfield";
    case ObstacleKind::kPointCloud: return "point_cloud";
    case ObstacleKind::kCorner: return "corner";
    case ObstacleKind::kTrench: return "trench";
    case ObstacleKind::kWave: return "wave";
  }
  return "unknown";
}

double HeightGrid::Height(double x, double y) const {
  return InterpolateGrid([this](std::size_t c, std::size_t r) { return Sample(c, r); }, cols, rows, x0, y0, cell, x, y);
}

double HeightGrid::MinHeight() const { return *std::min_element(heights.begin(), heights.end()); }
double HeightGrid::MaxHeight() const { return *std::max_element(heights.begin(), heights.end()); }

double Soil::SurfaceZ(double x, double y) const {
  if (heights_m.empty()) return surface_z_m;
  return InterpolateGrid([this](std::size_t c, std::size_t r) { return heights_m[(rows - 1 - r) * cols + c]; }, cols,
                         rows, x0_m, y0_m, cell_m, x, y);
}

std::unique_ptr<Obstacle> MakeBox(const Pose& pose, const Vec3& size) {
  return std::make_unique<BoxObstacle>(pose, size);
}

std::unique_ptr<Obstacle> MakeCylinder(const Pose& pose, double radius, double length) {
  return std::make_unique<CylinderObstacle>(pose, radius, length);
}

std::unique_ptr<Obstacle> MakeMesh(const mesh::Mesh& world_mesh) { return std::make_unique<MeshObstacle>(world_mesh); }

std::unique_ptr<Obstacle> MakeHeightfield(HeightGrid grid, double bottom) {
  return std::make_unique<HeightfieldObstacle>(std::move(grid), bottom);
}

std::unique_ptr<Obstacle> MakePointCloud(std::vector<Vec3> points, double radius) {
  return std::make_unique<PointCloudObstacle>(std::move(points), radius);
}

std::unique_ptr<Obstacle> MakeCorner(const Pose& pose, const CornerParams& p) {
  const double w = p.width_m / 2, t = p.thickness_m, floor = -p.depth_m;
  std::vector<LocalBox> parts = {
      {{-p.length_m, -w, floor - t}, {t, w, floor}},  // behind the floor O1
      {{0, -w, floor - t}, {t, w, p.height_m}},       // behind the wall O2
  };
  const LocalBox dig{{-p.length_m, -w, floor}, {0, w, floor}};
  return std::make_unique<SlabStencil>(ObstacleKind::kCorner, pose, std::move(parts), dig,
                                       "floor O1 " + Fmt(p.length_m) + " x " + Fmt(p.width_m) + " m at depth " +
                                           Fmt(p.depth_m) + " m, wall O2 up to " + Fmt(p.height_m) + " m");
}

std::unique_ptr<Obstacle> MakeTrench(const Pose& pose, const TrenchParams& p) {
  const double w = p.width_m / 2, t = p.thickness_m, floor = -p.depth_m;
  std::vector<LocalBox> parts = {
      {{0, -w - t, floor - t}, {p.length_m, w + t, floor}},    // below the floor
      {{0, w, floor - t}, {p.length_m, w + t, p.height_m}},    // behind the left wall
      {{0, -w - t, floor - t}, {p.length_m, -w, p.height_m}},  // behind the right wall
  };
  const LocalBox dig{{0, -w, floor}, {p.length_m, w, floor}};
  return std::make_unique<SlabStencil>(
      ObstacleKind::kTrench, pose, std::move(parts), dig,
      "length " + Fmt(p.length_m) + " m, width " + Fmt(p.width_m) + " m, depth " + Fmt(p.depth_m) + " m");
}

std::unique_ptr<Obstacle> MakeWave(const Pose& pose, const WaveParams& p) {
  return std::make_unique<WaveStencil>(pose, p);
}

double WaveSagBoundM(const WaveParams& p) {
  const double step = p.length_m / static_cast<double>(WaveStencil::SegmentCount(p));
  return p.amplitude_m * std::pow(2 * kPi / p.wavelength_m, 2) * step * step / 8;
}

}  // namespace tools::site
