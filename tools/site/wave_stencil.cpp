// The wave stencil (method §4): an undulating floor, measured through a
// fine polyline that stays below the curve.
#include "tools/site/obstacles.hpp"

#include <algorithm>
#include <cmath>

#include "tools/site/obstacle_common.hpp"

namespace tools::site {
namespace {

using detail::Fmt;
using detail::FmtVec;
using detail::kPi;
using detail::PosedBoxBounds;
using detail::Quoted;
using detail::SoilMax;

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
  // The solid is R x [-w/2, w/2], so a box's gap to it is the hypot of its
  // (x, z) rectangle's gap to R and its y gap; the cube's bounding box in
  // the local frame is such a box. R lies within the chord sag of the
  // polyline's polygon. The Lipschitz bound from the centre stays when it is
  // better (a turned pose's bounding box is larger than the cube).
  double CubeDistanceBelow(const Vec3& centre, double half_m, double cap) const override {
    const double reach = std::sqrt(3.0) * half_m;
    const double at_centre = Query(centre, cap + reach).distance_m;
    if (at_centre <= 0) return -1;
    const double lipschitz = std::clamp(at_centre - reach, 0.0, cap);
    const Vec3 l = pose_.ToLocal(centre);
    const Rot3& r = pose_.rotation;
    auto extent = [&](int a) { return half_m * (std::fabs(r.m[0][a]) + std::fabs(r.m[1][a]) + std::fabs(r.m[2][a])); };
    const double gap_y = std::max(std::fabs(l.y) - p_.width_m / 2 - extent(1), 0.0);
    // The centre's (x, z) distance to the polygon is at most at_centre + sag:
    // no segment farther than that can be the nearest.
    const double gap_xz = std::max(RectGap(l.x, l.z, extent(0), extent(2), at_centre + sag_) - sag_, 0.0);
    return std::max(lipschitz, std::min(cap, std::hypot(gap_xz, gap_y)));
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
  // Distance in (x, z) from the rectangle (cx, cz) ± (hx, hz) to the polyline
  // polygon {0 <= x <= L, bottom <= z <= poly(x)}, exact when below `upper`,
  // otherwise `upper`. Disjoint from the polygon, the rectangle's nearest
  // point pair has a vertex of the rectangle or of a boundary edge.
  double RectGap(double cx, double cz, double hx, double hz, double upper) const {
    const double x0 = cx - hx, x1 = cx + hx, z0 = cz - hz, z1 = cz + hz, len = p_.length_m;
    const double xa = std::max(x0, 0.0), xb = std::min(x1, len);
    if (xa <= xb && z1 >= bottom_) {
      double top = std::max(PolyAt(xa), PolyAt(xb));
      const std::size_t first = VertexAtOrAbove(xa), last = VertexAtOrAbove(xb);
      for (std::size_t i = first; i < last && i <= segments_; ++i) top = std::max(top, poly_[i]);
      if (z0 <= top) return 0;  // they overlap
    }
    auto point_gap = [&](double px, double pz) {
      return std::hypot(std::max(std::fabs(px - cx) - hx, 0.0), std::max(std::fabs(pz - cz) - hz, 0.0));
    };
    auto edge_gap = [&](double ax, double az, double bx, double bz) {
      double g = std::min(point_gap(ax, az), point_gap(bx, bz));
      for (const double qx : {x0, x1}) {
        for (const double qz : {z0, z1}) g = std::min(g, SegmentDistance(qx, qz, ax, az, bx, bz));
      }
      return g;
    };
    double best = std::min(upper, edge_gap(0, bottom_, len, bottom_));
    best = std::min(best, edge_gap(0, bottom_, 0, poly_[0]));
    best = std::min(best, edge_gap(len, bottom_, len, poly_[segments_]));
    // Only segments whose x range comes within `best` of the rectangle's.
    const std::size_t from = VertexAtOrAbove(x0 - best), to = std::min(segments_, VertexAtOrAbove(x1 + best));
    for (std::size_t i = from == 0 ? 0 : from - 1; i < to; ++i) {
      best = std::min(
          best, edge_gap(static_cast<double>(i) * step_, poly_[i], static_cast<double>(i + 1) * step_, poly_[i + 1]));
    }
    return best;
  }
  // The first polyline vertex at x or beyond (segments_ + 1 past the end).
  std::size_t VertexAtOrAbove(double x) const {
    const double u = std::ceil(std::clamp(x / step_, 0.0, static_cast<double>(segments_) + 1));
    return static_cast<std::size_t>(u);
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

std::unique_ptr<Obstacle> MakeWave(const Pose& pose, const WaveParams& p) {
  return std::make_unique<WaveStencil>(pose, p);
}

double WaveSagBoundM(const WaveParams& p) {
  const double step = p.length_m / static_cast<double>(WaveStencil::SegmentCount(p));
  return p.amplitude_m * std::pow(2 * kPi / p.wavelength_m, 2) * step * step / 8;
}

}  // namespace tools::site
