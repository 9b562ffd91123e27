#include "tools/machine/sphere_cover.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <queue>
#include <thread>
#include <unordered_map>

namespace tools::machine {
namespace {

using mesh::Aabb;
using mesh::Triangle;

constexpr double kUmPerMetre = 1e6;
// Slack every certificate point keeps inside its sphere before rounding;
// rounding to µm then only enlarges spheres.
constexpr double kMarginM = 10e-6;
// Rounding budget: the centre moves <= 0.87 µm and the radius grows by
// <= 3 µm; aiming this much below the target keeps β_bound <= target.
constexpr double kRoundingBudgetM = 5e-6;
constexpr double kMaxRadiusM = 0.98 * core::kMaxSphereRadiusUm / kUmPerMetre;
constexpr int kLevels = 3;  // root cells are 2^3 finest cells across

double Coord(const Vec3& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }
void SetCoord(Vec3& v, int axis, double value) { (axis == 0 ? v.x : axis == 1 ? v.y : v.z) = value; }

struct Tri {
  Vec3 a, b, c, n;
  Aabb box;
};

bool TriBoxOverlap(const Tri& t, const Vec3& lo, const Vec3& hi) {
  constexpr double kEps = 1e-9;
  if (t.box.max.x < lo.x - kEps || t.box.min.x > hi.x + kEps || t.box.max.y < lo.y - kEps ||
      t.box.min.y > hi.y + kEps || t.box.max.z < lo.z - kEps || t.box.min.z > hi.z + kEps) {
    return false;
  }
  const Vec3 c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
  const double reach = e.x * std::fabs(t.n.x) + e.y * std::fabs(t.n.y) + e.z * std::fabs(t.n.z);
  return std::fabs(Dot(t.n, c - t.a)) <= reach + kEps * (std::fabs(t.n.x) + std::fabs(t.n.y) + std::fabs(t.n.z));
}

// Sutherland–Hodgman clip of a triangle to a closed box (slightly grown, so
// the kept part is a superset). Returns the polygon's vertex count.
int ClipTriangle(const Tri& t, const Vec3& lo, const Vec3& hi, Vec3* out) {
  constexpr double kEps = 1e-9;
  Vec3 buf_a[16], buf_b[16];
  Vec3* cur = buf_a;
  Vec3* next = buf_b;
  int n = 3;
  cur[0] = t.a;
  cur[1] = t.b;
  cur[2] = t.c;
  for (int axis = 0; axis < 3 && n > 0; ++axis) {
    for (int side = 0; side < 2 && n > 0; ++side) {
      const double bound = side == 0 ? Coord(lo, axis) - kEps : Coord(hi, axis) + kEps;
      auto inside = [&](const Vec3& p) { return side == 0 ? Coord(p, axis) >= bound : Coord(p, axis) <= bound; };
      int m = 0;
      for (int i = 0; i < n; ++i) {
        const Vec3& p = cur[i];
        const Vec3& q = cur[(i + 1) % n];
        const bool pin = inside(p), qin = inside(q);
        if (pin) next[m++] = p;
        if (pin != qin) {
          const double s = (bound - Coord(p, axis)) / (Coord(q, axis) - Coord(p, axis));
          Vec3 x = p + (q - p) * s;
          SetCoord(x, axis, bound);
          next[m++] = x;
        }
      }
      std::swap(cur, next);
      n = m;
    }
  }
  for (int i = 0; i < n; ++i) out[i] = cur[i];
  return n;
}

double Dist2(const Vec3& a, const Vec3& b) { return Dot(a - b, a - b); }

// The octree of certificate cells, with per-node counts of uncovered leaves
// so that a large ball's gain is counted without visiting every cell.
class CellTree {
 public:
  struct Node {
    Vec3 lo;
    double edge = 0;
    std::int32_t parent = -1;
    std::uint32_t child_first = 0;
    std::uint32_t child_count = 0;
    std::int32_t leaf = -1;
    std::uint32_t uncovered = 0;
  };
  struct Leaf {
    std::uint32_t node = 0;
    std::uint32_t key_first = 0;
    std::uint32_t key_count = 0;  // 0: the cell is inside the solid; its 8 corners are the points
  };

  CellTree(const LinkGeometry& g, double h) : g_(g), h_(h) {
    const Aabb b = g.Bounds();
    root_edge_ = h * (1 << kLevels);
    origin_ = b.min - Vec3{h * 0.5, h * 0.5, h * 0.5};
    const Vec3 ext = b.max - origin_;
    nx_ = std::max(1, static_cast<int>(std::ceil(ext.x / root_edge_ + 1e-9)));
    ny_ = std::max(1, static_cast<int>(std::ceil(ext.y / root_edge_ + 1e-9)));
    nz_ = std::max(1, static_cast<int>(std::ceil(ext.z / root_edge_ + 1e-9)));
    for (const auto& poly : g.OuterPolyhedra()) {
      for (const Triangle& t : poly) {
        Tri tri{t.a, t.b, t.c, Cross(t.b - t.a, t.c - t.a), {}};
        if (Dot(tri.n, tri.n) == 0) continue;  // no area: covered by its neighbours' clips
        tri.box.min = {std::min({t.a.x, t.b.x, t.c.x}), std::min({t.a.y, t.b.y, t.c.y}), std::min({t.a.z, t.b.z, t.c.z})};
        tri.box.max = {std::max({t.a.x, t.b.x, t.c.x}), std::max({t.a.y, t.b.y, t.c.y}), std::max({t.a.z, t.b.z, t.c.z})};
        tris_.push_back(tri);
      }
    }
    // Bin triangles into root cells by bounding box.
    std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(nx_) * ny_ * nz_);
    for (std::uint32_t i = 0; i < tris_.size(); ++i) {
      int r0[3], r1[3];
      RootRange(tris_[i].box.min, tris_[i].box.max, r0, r1);
      for (int z = r0[2]; z <= r1[2]; ++z) {
        for (int y = r0[1]; y <= r1[1]; ++y) {
          for (int x = r0[0]; x <= r1[0]; ++x) bins[RootIndex(x, y, z)].push_back(i);
        }
      }
    }
    roots_.assign(bins.size(), -1);
    for (int z = 0; z < nz_; ++z) {
      for (int y = 0; y < ny_; ++y) {
        for (int x = 0; x < nx_; ++x) {
          const Vec3 lo = origin_ + Vec3{x * root_edge_, y * root_edge_, z * root_edge_};
          roots_[RootIndex(x, y, z)] = Build(lo, root_edge_, bins[RootIndex(x, y, z)], -1);
        }
      }
    }
    // Parents were unknown while children were built first.
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      for (std::uint32_t k = 0; k < nodes_[i].child_count; ++k) nodes_[children_[nodes_[i].child_first + k]].parent = static_cast<std::int32_t>(i);
    }
    covered_by_.assign(leaves_.size(), -1);
  }

  std::size_t leaf_count() const { return leaves_.size(); }
  std::size_t point_count() const {
    std::size_t n = 0;
    for (const Leaf& l : leaves_) n += l.key_count == 0 ? 8 : l.key_count;
    return n;
  }
  std::size_t uncovered() const {
    std::size_t n = 0;
    for (std::int32_t r : roots_) n += r >= 0 ? nodes_[static_cast<std::size_t>(r)].uncovered : 0;
    return n;
  }
  const std::vector<Leaf>& leaves() const { return leaves_; }
  const std::vector<Vec3>& keys() const { return keys_; }
  const Node& node(std::uint32_t i) const { return nodes_[i]; }
  Vec3 origin() const { return origin_; }

  // Number of uncovered leaves whose points all lie within rr of c.
  std::uint32_t Gain(const Vec3& c, double rr) const {
    std::uint32_t total = 0;
    ForRoots(c, rr, [&](std::uint32_t n) { total += GainAt(n, c, rr * rr); });
    return total;
  }

  // Marks the uncovered leaves that the ball covers; returns how many.
  std::uint32_t Mark(const Vec3& c, double rr, std::int32_t sphere) {
    std::vector<std::uint32_t> hit;
    ForRoots(c, rr, [&](std::uint32_t n) { Collect(n, c, rr * rr, true, hit); });
    for (std::uint32_t leaf : hit) {
      covered_by_[leaf] = sphere;
      for (std::int32_t n = static_cast<std::int32_t>(leaves_[leaf].node); n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent) {
        --nodes_[static_cast<std::size_t>(n)].uncovered;
      }
    }
    return static_cast<std::uint32_t>(hit.size());
  }

  // Every leaf (covered or not) the ball covers.
  std::vector<std::uint32_t> Covered(const Vec3& c, double rr) const {
    std::vector<std::uint32_t> hit;
    ForRoots(c, rr, [&](std::uint32_t n) { Collect(n, c, rr * rr, false, hit); });
    return hit;
  }

  // Leaves no ball has covered.
  std::vector<std::uint32_t> UncoveredLeaves() const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t i = 0; i < leaves_.size(); ++i) {
      if (covered_by_[i] < 0) out.push_back(i);
    }
    return out;
  }

  bool LeafCovered(std::uint32_t leaf, const Vec3& c, double rr2) const {
    const Leaf& l = leaves_[leaf];
    if (l.key_count == 0) return FarCorner2(nodes_[l.node], c) <= rr2;
    for (std::uint32_t k = l.key_first; k < l.key_first + l.key_count; ++k) {
      if (Dist2(keys_[k], c) > rr2) return false;
    }
    return true;
  }

  // Centre of a leaf's points and the distance to the farthest of them.
  void LeafBall(std::uint32_t leaf, Vec3& centre, double& radius) const {
    const Leaf& l = leaves_[leaf];
    const Node& n = nodes_[l.node];
    std::vector<Vec3> pts;
    if (l.key_count == 0) {
      for (int i = 0; i < 8; ++i) pts.push_back(n.lo + Vec3{(i & 1) * n.edge, ((i >> 1) & 1) * n.edge, ((i >> 2) & 1) * n.edge});
    } else {
      pts.assign(keys_.begin() + l.key_first, keys_.begin() + l.key_first + l.key_count);
    }
    Aabb b{pts[0], pts[0]};
    for (const Vec3& p : pts) {
      b.min = {std::min(b.min.x, p.x), std::min(b.min.y, p.y), std::min(b.min.z, p.z)};
      b.max = {std::max(b.max.x, p.x), std::max(b.max.y, p.y), std::max(b.max.z, p.z)};
    }
    centre = (b.min + b.max) * 0.5;
    radius = 0;
    for (const Vec3& p : pts) radius = std::max(radius, Norm(p - centre));
  }

 private:
  int RootIndex(int x, int y, int z) const { return (z * ny_ + y) * nx_ + x; }

  void RootRange(const Vec3& lo, const Vec3& hi, int* r0, int* r1) const {
    const int n[3] = {nx_, ny_, nz_};
    for (int a = 0; a < 3; ++a) {
      r0[a] = std::clamp(static_cast<int>(std::floor((Coord(lo, a) - Coord(origin_, a)) / root_edge_)), 0, n[a] - 1);
      r1[a] = std::clamp(static_cast<int>(std::floor((Coord(hi, a) - Coord(origin_, a)) / root_edge_)), 0, n[a] - 1);
    }
  }

  template <class F>
  void ForRoots(const Vec3& c, double rr, F&& f) const {
    int r0[3], r1[3];
    RootRange(c - Vec3{rr, rr, rr}, c + Vec3{rr, rr, rr}, r0, r1);
    for (int z = r0[2]; z <= r1[2]; ++z) {
      for (int y = r0[1]; y <= r1[1]; ++y) {
        for (int x = r0[0]; x <= r1[0]; ++x) {
          const std::int32_t n = roots_[RootIndex(x, y, z)];
          if (n >= 0) f(static_cast<std::uint32_t>(n));
        }
      }
    }
  }

  static double Near2(const Node& n, const Vec3& c) {
    double d = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = Coord(n.lo, a), hi = lo + n.edge, v = Coord(c, a);
      const double e = v < lo ? lo - v : v > hi ? v - hi : 0;
      d += e * e;
    }
    return d;
  }

  static double FarCorner2(const Node& n, const Vec3& c) {
    double d = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = Coord(n.lo, a), hi = lo + n.edge, v = Coord(c, a);
      const double e = std::max(std::fabs(v - lo), std::fabs(v - hi));
      d += e * e;
    }
    return d;
  }

  std::uint32_t GainAt(std::uint32_t i, const Vec3& c, double rr2) const {
    const Node& n = nodes_[i];
    if (n.uncovered == 0 || Near2(n, c) > rr2) return 0;
    if (FarCorner2(n, c) <= rr2) return n.uncovered;
    if (n.leaf >= 0) return LeafCovered(static_cast<std::uint32_t>(n.leaf), c, rr2) ? 1u : 0u;
    std::uint32_t total = 0;
    for (std::uint32_t k = 0; k < n.child_count; ++k) total += GainAt(children_[n.child_first + k], c, rr2);
    return total;
  }

  // Leaves under node i that the ball covers; with `only_uncovered`, only
  // those not covered yet.
  void Collect(std::uint32_t i, const Vec3& c, double rr2, bool only_uncovered, std::vector<std::uint32_t>& out) const {
    const Node& n = nodes_[i];
    if ((only_uncovered && n.uncovered == 0) || Near2(n, c) > rr2) return;
    if (n.leaf >= 0) {
      const auto leaf = static_cast<std::uint32_t>(n.leaf);
      if ((!only_uncovered || covered_by_[leaf] < 0) && LeafCovered(leaf, c, rr2)) out.push_back(leaf);
      return;
    }
    for (std::uint32_t k = 0; k < n.child_count; ++k) Collect(children_[n.child_first + k], c, rr2, only_uncovered, out);
  }

  std::int32_t NewLeaf(const Vec3& lo, double edge, std::uint32_t key_first, std::uint32_t key_count) {
    const auto idx = static_cast<std::int32_t>(nodes_.size());
    Node n;
    n.lo = lo;
    n.edge = edge;
    n.leaf = static_cast<std::int32_t>(leaves_.size());
    n.uncovered = 1;
    nodes_.push_back(n);
    leaves_.push_back({static_cast<std::uint32_t>(idx), key_first, key_count});
    return idx;
  }

  // Builds the subtree of one cell; -1 when the cell misses the solid.
  std::int32_t Build(const Vec3& lo, double edge, const std::vector<std::uint32_t>& candidates, std::int32_t parent) {
    const Vec3 hi = lo + Vec3{edge, edge, edge};
    std::vector<std::uint32_t> tris;
    for (std::uint32_t t : candidates) {
      if (TriBoxOverlap(tris_[t], lo, hi)) tris.push_back(t);
    }
    const Vec3 centre = lo + Vec3{edge, edge, edge} * 0.5;
    const bool finest = edge <= h_ * 1.0001;
    if (tris.empty()) {
      if (!g_.MaybeInsideOuter(centre)) return -1;
      // Inside: keep cells small near the surface, where spheres are small.
      if (finest || g_.Depth(centre) >= 1.5 * edge) return NewLeaf(lo, edge, 0, 0);
    } else if (finest) {
      const auto first = static_cast<std::uint32_t>(keys_.size());
      bool all_corners_inside = true;
      for (int i = 0; i < 8; ++i) {
        const Vec3 p = lo + Vec3{(i & 1) * edge, ((i >> 1) & 1) * edge, ((i >> 2) & 1) * edge};
        if (g_.MaybeInsideOuter(p)) {
          keys_.push_back(p);
        } else {
          all_corners_inside = false;
        }
      }
      if (all_corners_inside) {  // the whole cell is inside: its corners suffice
        keys_.resize(first);
        return NewLeaf(lo, edge, 0, 0);
      }
      Vec3 poly[16];
      for (std::uint32_t t : tris) {
        const int n = ClipTriangle(tris_[t], lo, hi, poly);
        for (int k = 0; k < n; ++k) keys_.push_back(poly[k]);
      }
      const auto count = static_cast<std::uint32_t>(keys_.size()) - first;
      if (count == 0) return -1;
      return NewLeaf(lo, edge, first, count);
    }
    // Split into eight.
    std::int32_t kids[8];
    std::uint32_t uncovered = 0;
    int kid_count = 0;
    const double half = edge * 0.5;
    for (int i = 0; i < 8; ++i) {
      const Vec3 clo = lo + Vec3{(i & 1) * half, ((i >> 1) & 1) * half, ((i >> 2) & 1) * half};
      const std::int32_t k = Build(clo, half, tris, -1);
      if (k >= 0) {
        kids[kid_count++] = k;
        uncovered += nodes_[static_cast<std::size_t>(k)].uncovered;
      }
    }
    if (kid_count == 0) return -1;
    const auto idx = static_cast<std::int32_t>(nodes_.size());
    Node n;
    n.lo = lo;
    n.edge = edge;
    n.parent = parent;
    n.child_first = static_cast<std::uint32_t>(children_.size());
    n.child_count = static_cast<std::uint32_t>(kid_count);
    n.uncovered = uncovered;
    for (int i = 0; i < kid_count; ++i) children_.push_back(static_cast<std::uint32_t>(kids[i]));
    nodes_.push_back(n);
    return idx;
  }

  const LinkGeometry& g_;
  double h_;
  double root_edge_ = 0;
  Vec3 origin_;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<Tri> tris_;
  std::vector<std::int32_t> roots_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> children_;
  std::vector<Leaf> leaves_;
  std::vector<Vec3> keys_;
  std::vector<std::int32_t> covered_by_;
};

struct Candidate {
  Vec3 c;
  double r;
};

// A uniform grid of sphere references for "which spheres are near p".
class SphereGrid {
 public:
  explicit SphereGrid(const std::vector<core::SphereUm>& spheres) : spheres_(spheres) {
    if (spheres.empty()) return;
    double rmax = 0;
    lo_ = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
    for (const auto& s : spheres) {
      const Vec3 c = Centre(s);
      lo_ = {std::min(lo_.x, c.x), std::min(lo_.y, c.y), std::min(lo_.z, c.z)};
      rmax = std::max(rmax, s.radius_um / kUmPerMetre);
    }
    cell_ = std::max(0.05, rmax);
    lo_ = lo_ - Vec3{rmax, rmax, rmax} * 1.01;
    for (std::uint32_t i = 0; i < spheres.size(); ++i) {
      const Vec3 c = Centre(spheres[i]);
      const double r = spheres[i].radius_um / kUmPerMetre;
      const auto a = Key(c - Vec3{r, r, r}), b = Key(c + Vec3{r, r, r});
      for (std::int64_t z = a[2]; z <= b[2]; ++z) {
        for (std::int64_t y = a[1]; y <= b[1]; ++y) {
          for (std::int64_t x = a[0]; x <= b[0]; ++x) buckets_[Hash(x, y, z)].push_back(i);
        }
      }
    }
  }

  static Vec3 Centre(const core::SphereUm& s) {
    return Vec3{double(s.centre_um.x), double(s.centre_um.y), double(s.centre_um.z)} * (1.0 / kUmPerMetre);
  }

  // min over spheres of |p - c| - r (m); +inf far from every sphere.
  double Excess(const Vec3& p) const {
    double best = std::numeric_limits<double>::infinity();
    const auto k = Key(p);
    const auto it = buckets_.find(Hash(k[0], k[1], k[2]));
    if (it == buckets_.end()) return best;
    for (std::uint32_t i : it->second) {
      best = std::min(best, Norm(p - Centre(spheres_[i])) - spheres_[i].radius_um / kUmPerMetre);
    }
    return best;
  }

 private:
  std::array<std::int64_t, 3> Key(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor((p.x - lo_.x) / cell_)),
            static_cast<std::int64_t>(std::floor((p.y - lo_.y) / cell_)),
            static_cast<std::int64_t>(std::floor((p.z - lo_.z) / cell_))};
  }
  static std::uint64_t Hash(std::int64_t x, std::int64_t y, std::int64_t z) {
    return (static_cast<std::uint64_t>(x) * 73856093u) ^ (static_cast<std::uint64_t>(y) * 19349663u) ^
           (static_cast<std::uint64_t>(z) * 83492791u);
  }

  const std::vector<core::SphereUm>& spheres_;
  Vec3 lo_;
  double cell_ = 1;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> buckets_;
};

core::SphereUm Round(const Vec3& c, double r) {
  auto um = [](double m) { return static_cast<std::int32_t>(std::llround(m * kUmPerMetre)); };
  // ceil, plus 2 µm: covers the <= 0.87 µm the centre moved, and then some.
  const auto r_um = static_cast<std::int32_t>(std::ceil(r * kUmPerMetre)) + 2;
  return {{um(c.x), um(c.y), um(c.z)}, r_um};
}

void Progress(const CoverOptions& o, const char* fmt, double a, double b = 0, double c = 0) {
  if (!o.progress) return;
  std::fprintf(stderr, "  %s: ", o.label.c_str());
  std::fprintf(stderr, fmt, a, b, c);
  std::fprintf(stderr, "\n");
}

}  // namespace

double CoverageGap(const std::vector<core::SphereUm>& spheres, const std::vector<Vec3>& points) {
  if (points.empty()) return 0;
  if (spheres.empty()) return std::numeric_limits<double>::infinity();
  const SphereGrid grid(spheres);
  double gap = 0;
  for (const Vec3& p : points) {
    double e = grid.Excess(p);
    if (!std::isfinite(e)) {  // far from the grid: the brute-force answer
      for (const auto& s : spheres) e = std::min(e, Norm(p - SphereGrid::Centre(s)) - s.radius_um / kUmPerMetre);
    }
    gap = std::max(gap, e);
  }
  return gap;
}

std::vector<Vec3> SampleInterior(const LinkGeometry& g, double spacing) {
  std::vector<Vec3> out;
  if (g.empty()) return out;
  const Aabb b = g.Bounds();
  const int nx = static_cast<int>((b.max.x - b.min.x) / spacing) + 1;
  const int ny = static_cast<int>((b.max.y - b.min.y) / spacing) + 1;
  const int nz = static_cast<int>((b.max.z - b.min.z) / spacing) + 1;
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const Vec3 p = b.min + Vec3{(x + 0.5) * spacing, (y + 0.5) * spacing, (z + 0.5) * spacing};
        if (g.Depth(p) > 0) out.push_back(p);
      }
    }
  }
  return out;
}

double SampledBeta(const LinkGeometry& g, const std::vector<core::SphereUm>& spheres, int directions) {
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  double beta = 0;
  for (const auto& s : spheres) {
    const Vec3 c = SphereGrid::Centre(s);
    const double r = s.radius_um / kUmPerMetre;
    for (int i = 0; i < directions; ++i) {
      const double z = 1 - 2 * (i + 0.5) / directions;
      const double rho = std::sqrt(std::max(0.0, 1 - z * z));
      const Vec3 q = c + Vec3{rho * std::cos(golden * i), rho * std::sin(golden * i), z} * r;
      beta = std::max(beta, g.Distance(q));
    }
  }
  return beta;
}

double BetaBound(const LinkGeometry& g, const std::vector<core::SphereUm>& spheres) {
  double beta = 0;
  for (const auto& s : spheres) {
    const Vec3 c = SphereGrid::Centre(s);
    const double r = s.radius_um / kUmPerMetre;
    const double depth = g.Depth(c);
    beta = std::max(beta, depth > 0 ? r - depth : r + g.Distance(c));
  }
  return beta;
}

CoverResult CoverLink(const LinkGeometry& g, const CoverOptions& o) {
  CoverResult result;
  if (g.empty()) return result;
  const double accuracy = o.accuracy_m;
  const double h = o.cell_m > 0 ? o.cell_m : accuracy / 4;
  const double spacing = o.candidate_m > 0 ? o.candidate_m : 2 * h;

  CellTree tree(g, h);
  result.certificate_cells = tree.leaf_count();
  result.certificate_points = tree.point_count();
  Progress(o, "%.0f certificate cells, %.0f points", double(tree.leaf_count()), double(tree.point_count()));

  // Candidate centres: a lattice inside the solid, plus, where the lattice
  // misses a thin part, the centres of surface cells that are inside.
  std::vector<Candidate> cands;
  const double a_eff = accuracy - kRoundingBudgetM;
  {
    const Aabb b = g.Bounds();
    const int nx = static_cast<int>((b.max.x - b.min.x) / spacing) + 1;
    const int ny = static_cast<int>((b.max.y - b.min.y) / spacing) + 1;
    const int nz = static_cast<int>((b.max.z - b.min.z) / spacing) + 1;
    std::vector<char> has(static_cast<std::size_t>(nx) * ny * nz, 0);
    auto lattice = [&](const Vec3& p) -> long {
      const int x = static_cast<int>(std::floor((p.x - b.min.x) / spacing));
      const int y = static_cast<int>(std::floor((p.y - b.min.y) / spacing));
      const int z = static_cast<int>(std::floor((p.z - b.min.z) / spacing));
      if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return -1;
      return (static_cast<long>(z) * ny + y) * nx + x;
    };
    for (int z = 0; z < nz; ++z) {
      for (int y = 0; y < ny; ++y) {
        for (int x = 0; x < nx; ++x) {
          const Vec3 p = b.min + Vec3{(x + 0.5) * spacing, (y + 0.5) * spacing, (z + 0.5) * spacing};
          const double d = g.Depth(p);
          if (d > 0) {
            cands.push_back({p, std::min(d + a_eff, kMaxRadiusM)});
            has[static_cast<std::size_t>((static_cast<long>(z) * ny + y) * nx + x)] = 1;
          }
        }
      }
    }
    for (std::uint32_t i = 0; i < tree.leaf_count(); ++i) {
      if (tree.leaves()[i].key_count == 0) continue;
      Vec3 c;
      double r;
      tree.LeafBall(i, c, r);
      const long k = lattice(c);
      if (k < 0 || has[static_cast<std::size_t>(k)]) continue;
      const double d = g.Depth(c);
      if (d <= 0) continue;
      cands.push_back({c, std::min(d + a_eff, kMaxRadiusM)});
      has[static_cast<std::size_t>(k)] = 1;
    }
  }
  Progress(o, "%.0f candidate centres", double(cands.size()));

  // Lazy greedy: gains only fall as cells get covered, so a stale gain is an
  // upper bound and the best candidate is found by re-evaluating the top.
  std::vector<std::uint32_t> gain(cands.size());
  {
    const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        for (std::size_t i = t; i < cands.size(); i += threads) gain[i] = tree.Gain(cands[i].c, cands[i].r - kMarginM);
      });
    }
    for (auto& th : pool) th.join();
  }
  using Entry = std::pair<std::uint32_t, std::uint32_t>;  // gain, candidate
  std::priority_queue<Entry> heap;
  for (std::uint32_t i = 0; i < cands.size(); ++i) {
    if (gain[i] > 0) heap.push({gain[i], i});
  }
  std::vector<Candidate> chosen;
  while (!heap.empty() && tree.uncovered() > 0) {
    const Entry top = heap.top();
    heap.pop();
    const Candidate& cand = cands[top.second];
    const std::uint32_t now = tree.Gain(cand.c, cand.r - kMarginM);
    if (now == 0) continue;
    if (!heap.empty() && now < heap.top().first) {
      heap.push({now, top.second});
      continue;
    }
    tree.Mark(cand.c, cand.r - kMarginM, static_cast<std::int32_t>(chosen.size()));
    chosen.push_back(cand);
  }
  Progress(o, "greedy chose %.0f spheres", double(chosen.size()));

  // Cells no candidate reaches (tiny features between lattice points): a
  // sphere of their own, centred on their points.
  for (std::uint32_t leaf : tree.UncoveredLeaves()) {
    Vec3 c;
    double r;
    tree.LeafBall(leaf, c, r);
    const Candidate extra{c, r + 2 * kMarginM};
    tree.Mark(extra.c, extra.r - kMarginM, static_cast<std::int32_t>(chosen.size()));
    chosen.push_back(extra);
    ++result.fallback_spheres;
  }

  // Remove spheres whose every cell another sphere also covers, smallest
  // contribution first.
  {
    std::vector<std::vector<std::uint32_t>> covers(chosen.size());
    std::vector<std::uint32_t> count(tree.leaf_count(), 0);
    for (std::size_t s = 0; s < chosen.size(); ++s) {
      covers[s] = tree.Covered(chosen[s].c, chosen[s].r - kMarginM);
      for (std::uint32_t l : covers[s]) ++count[l];
    }
    std::vector<std::size_t> order(chosen.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return covers[a].size() != covers[b].size() ? covers[a].size() < covers[b].size() : a < b;
    });
    std::vector<char> keep(chosen.size(), 1);
    for (std::size_t s : order) {
      bool redundant = true;
      for (std::uint32_t l : covers[s]) redundant = redundant && count[l] >= 2;
      if (!redundant) continue;
      keep[s] = 0;
      for (std::uint32_t l : covers[s]) --count[l];
    }
    std::vector<Candidate> kept;
    for (std::size_t s = 0; s < chosen.size(); ++s) {
      if (keep[s]) kept.push_back(chosen[s]);
    }
    chosen.swap(kept);
  }

  // Round to µm (outwards) and re-check the certificate on what is emitted.
  for (const Candidate& c : chosen) result.spheres.push_back(Round(c.c, c.r));
  {
    std::vector<char> ok(tree.leaf_count(), 0);
    for (const auto& s : result.spheres) {
      for (std::uint32_t l : tree.Covered(SphereGrid::Centre(s), s.radius_um / kUmPerMetre)) ok[l] = 1;
    }
    result.uncovered_cells = static_cast<std::size_t>(std::count(ok.begin(), ok.end(), 0));
  }

  result.beta_bound_m = BetaBound(g, result.spheres);
  result.beta_sampled_m = SampledBeta(g, result.spheres, 256);

  // Independent check: dense samples of the true surface and interior.
  std::vector<Vec3> samples = g.SampleSurface(std::min(h / 2, accuracy / 8));
  const std::vector<Vec3> inside = SampleInterior(g, h);
  samples.insert(samples.end(), inside.begin(), inside.end());
  result.samples = samples.size();
  result.coverage_gap_m = CoverageGap(result.spheres, samples);
  Progress(o, "%.0f spheres, beta <= %.4f m (sampled %.4f m)", double(result.spheres.size()), result.beta_bound_m,
           result.beta_sampled_m);
  return result;
}

}  // namespace tools::machine
