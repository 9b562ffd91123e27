#include "tools/machine/sphere_cover.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <queue>
#include <thread>
#include <unordered_map>

#include "tools/common/tool_error.hpp"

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
// Memory guards (a few hundred bytes per surface cell, 9 per lattice point).
constexpr double kMaxSurfaceCells = 4e6;
constexpr double kMaxLatticePoints = 4e7;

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

// The octree of certificate cells. Each node keeps the tight box of the
// certificate points below it, how many of its leaves are still uncovered
// and their summed weight, so that a ball's gain is counted without visiting
// every cell it contains.
class CellTree {
 public:
  struct Node {
    Vec3 bmin, bmax;  // tight box of the certificate points below (inside the cell)
    std::int32_t parent = -1;
    std::uint32_t child_first = 0;
    std::uint32_t child_count = 0;
    std::int32_t leaf = -1;
    std::uint32_t uncovered = 0;
    double weight = 0;  // summed weight of the uncovered leaves below
  };
  struct Leaf {
    std::uint32_t node = 0;
    std::uint32_t key_first = 0;
    std::uint32_t key_count = 0;  // 0: the cell is inside the solid; its 8 corners are the points
    Vec3 mean;                    // centroid of the points: inside their hull
    double reach = 0;             // distance from the centroid to the farthest point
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
        if (Dot(tri.n, tri.n) == 0) continue;  // no area: its edges belong to neighbours
        tri.box.min = {std::min({t.a.x, t.b.x, t.c.x}), std::min({t.a.y, t.b.y, t.c.y}),
                       std::min({t.a.z, t.b.z, t.c.z})};
        tri.box.max = {std::max({t.a.x, t.b.x, t.c.x}), std::max({t.a.y, t.b.y, t.c.y}),
                       std::max({t.a.z, t.b.z, t.c.z})};
        tris_.push_back(tri);
      }
    }
    // Bin triangles into root cells by bounding box.
    std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) *
                                                 static_cast<std::size_t>(nz_));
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
          roots_[RootIndex(x, y, z)] = Build(lo, root_edge_, bins[RootIndex(x, y, z)]);
        }
      }
    }
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      for (std::uint32_t k = 0; k < nodes_[i].child_count; ++k) {
        nodes_[children_[nodes_[i].child_first + k]].parent = static_cast<std::int32_t>(i);
      }
    }
    covered_by_.assign(leaves_.size(), -1);
    leaf_weight_.assign(leaves_.size(), 1.0);
    for (const Leaf& l : leaves_) AddUp(l.node, 1.0);
    uncovered_total_ = leaves_.size();
  }

  std::size_t leaf_count() const { return leaves_.size(); }
  std::size_t node_count() const { return nodes_.size(); }
  std::size_t point_count() const {
    std::size_t n = 0;
    for (const Leaf& l : leaves_) n += l.key_count == 0 ? 8 : l.key_count;
    return n;
  }
  std::size_t uncovered() const { return uncovered_total_; }
  const std::vector<Leaf>& leaves() const { return leaves_; }

  // The ball's cover, compactly: the largest nodes whose points all lie in
  // it, and the single leaves it covers under nodes it only overlaps.
  std::vector<std::uint32_t> CoverList(const Vec3& c, double rr) const {
    std::vector<std::uint32_t> out;
    ForRoots(c, rr, [&](std::uint32_t n) { ListAt(n, c, rr * rr, out); });
    return out;
  }

  // Every leaf under the nodes of a cover list.
  std::vector<std::uint32_t> Leaves(const std::vector<std::uint32_t>& list) const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t n : list) LeavesUnder(n, out);
    return out;
  }

  // Leaf weight = 1 / (number of candidates covering it)^power: the greedy
  // step then favours cells few candidates can cover (edges, corners, thin
  // features) over the easy ones.
  void SetWeights(const std::vector<std::vector<std::uint32_t>>& lists, double power) {
    std::vector<std::uint32_t> adds(nodes_.size(), 0);
    for (const auto& list : lists) {
      for (std::uint32_t n : list) ++adds[n];
    }
    for (Node& n : nodes_) n.weight = 0;
    for (std::uint32_t i = 0; i < leaves_.size(); ++i) {
      std::uint32_t count = 0;
      for (std::int32_t n = static_cast<std::int32_t>(leaves_[i].node); n >= 0;
           n = nodes_[static_cast<std::size_t>(n)].parent) {
        count += adds[static_cast<std::size_t>(n)];
      }
      leaf_weight_[i] = power == 0 ? 1.0 : std::pow(double(std::max<std::uint32_t>(count, 1)), -power);
      if (covered_by_[i] < 0) {
        for (std::int32_t n = static_cast<std::int32_t>(leaves_[i].node); n >= 0;
             n = nodes_[static_cast<std::size_t>(n)].parent) {
          nodes_[static_cast<std::size_t>(n)].weight += leaf_weight_[i];
        }
      }
    }
  }

  // Weight of the still uncovered leaves of a cover list.
  double Gain(const std::vector<std::uint32_t>& list) const {
    double total = 0;
    for (std::uint32_t n : list) {
      if (nodes_[n].uncovered > 0) total += std::max(0.0, nodes_[n].weight);
    }
    return total;
  }

  // Marks the uncovered leaves of a cover list as covered by `sphere`.
  std::uint32_t Mark(const std::vector<std::uint32_t>& list, std::int32_t sphere) {
    std::vector<std::uint32_t> hit;
    for (std::uint32_t n : list) UncoveredUnder(n, hit);
    for (std::uint32_t leaf : hit) {
      covered_by_[leaf] = sphere;
      AddUp(leaves_[leaf].node, -leaf_weight_[leaf]);
    }
    uncovered_total_ -= hit.size();
    return static_cast<std::uint32_t>(hit.size());
  }

  bool Covered(std::uint32_t leaf) const { return covered_by_[leaf] >= 0; }

  std::vector<std::uint32_t> UncoveredLeaves() const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t i = 0; i < leaves_.size(); ++i) {
      if (covered_by_[i] < 0) out.push_back(i);
    }
    return out;
  }

  bool LeafCovered(std::uint32_t leaf, const Vec3& c, double rr2) const {
    const Leaf& l = leaves_[leaf];
    if (FarCorner2(nodes_[l.node], c) <= rr2) return true;
    if (l.key_count == 0) return false;
    // The centroid is in the points' hull, so the farthest point is at least
    // as far as it; and no point is farther than centroid + reach.
    const double d2 = Dist2(l.mean, c);
    if (d2 > rr2) return false;
    if (std::sqrt(d2) + l.reach <= std::sqrt(rr2)) return true;
    for (std::uint32_t k = l.key_first; k < l.key_first + l.key_count; ++k) {
      if (Dist2(keys_[k], c) > rr2) return false;
    }
    return true;
  }

  // A ball around a leaf's points: their box centre and farthest distance.
  void LeafBall(std::uint32_t leaf, Vec3& centre, double& radius) const {
    const Leaf& l = leaves_[leaf];
    const Node& n = nodes_[l.node];
    centre = (n.bmin + n.bmax) * 0.5;
    radius = 0;
    if (l.key_count == 0) {
      radius = Norm(n.bmax - n.bmin) * 0.5;
      return;
    }
    for (std::uint32_t k = l.key_first; k < l.key_first + l.key_count; ++k)
      radius = std::max(radius, Norm(keys_[k] - centre));
  }

 private:
  std::size_t RootIndex(int x, int y, int z) const { return static_cast<std::size_t>((z * ny_ + y) * nx_ + x); }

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

  void AddUp(std::uint32_t node, double w) {
    const bool cover = w < 0;
    for (std::int32_t n = static_cast<std::int32_t>(node); n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent) {
      Node& x = nodes_[static_cast<std::size_t>(n)];
      x.weight += w;
      if (cover) {
        --x.uncovered;
      } else {
        ++x.uncovered;
      }
    }
  }

  // Both tests use the tight box of the points, not the cell: near the
  // surface most of a cell is outside the solid and has no points.
  static double Near2(const Node& n, const Vec3& c) {
    double d = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = Coord(n.bmin, a), hi = Coord(n.bmax, a), v = Coord(c, a);
      const double e = v < lo ? lo - v : v > hi ? v - hi : 0;
      d += e * e;
    }
    return d;
  }

  static double FarCorner2(const Node& n, const Vec3& c) {
    double d = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = Coord(n.bmin, a), hi = Coord(n.bmax, a), v = Coord(c, a);
      const double e = std::max(std::fabs(v - lo), std::fabs(v - hi));
      d += e * e;
    }
    return d;
  }

  void ListAt(std::uint32_t i, const Vec3& c, double rr2, std::vector<std::uint32_t>& out) const {
    const Node& n = nodes_[i];
    if (Near2(n, c) > rr2) return;
    if (FarCorner2(n, c) <= rr2) {
      out.push_back(i);
      return;
    }
    if (n.leaf >= 0) {
      if (LeafCovered(static_cast<std::uint32_t>(n.leaf), c, rr2)) out.push_back(i);
      return;
    }
    for (std::uint32_t k = 0; k < n.child_count; ++k) ListAt(children_[n.child_first + k], c, rr2, out);
  }

  void LeavesUnder(std::uint32_t i, std::vector<std::uint32_t>& out) const {
    const Node& n = nodes_[i];
    if (n.leaf >= 0) {
      out.push_back(static_cast<std::uint32_t>(n.leaf));
      return;
    }
    for (std::uint32_t k = 0; k < n.child_count; ++k) LeavesUnder(children_[n.child_first + k], out);
  }

  void UncoveredUnder(std::uint32_t i, std::vector<std::uint32_t>& out) const {
    const Node& n = nodes_[i];
    if (n.uncovered == 0) return;
    if (n.leaf >= 0) {
      out.push_back(static_cast<std::uint32_t>(n.leaf));
      return;
    }
    for (std::uint32_t k = 0; k < n.child_count; ++k) UncoveredUnder(children_[n.child_first + k], out);
  }

  std::int32_t NewLeaf(const Vec3& lo, double edge, std::uint32_t key_first, std::uint32_t key_count) {
    const auto idx = static_cast<std::int32_t>(nodes_.size());
    Node n;
    n.leaf = static_cast<std::int32_t>(leaves_.size());
    n.bmin = lo;
    n.bmax = lo + Vec3{edge, edge, edge};
    Leaf leaf{static_cast<std::uint32_t>(idx), key_first, key_count, {}, 0};
    if (key_count > 0) {
      n.bmin = n.bmax = keys_[key_first];
      Vec3 sum;
      for (std::uint32_t k = key_first; k < key_first + key_count; ++k) {
        const Vec3& p = keys_[k];
        n.bmin = {std::min(n.bmin.x, p.x), std::min(n.bmin.y, p.y), std::min(n.bmin.z, p.z)};
        n.bmax = {std::max(n.bmax.x, p.x), std::max(n.bmax.y, p.y), std::max(n.bmax.z, p.z)};
        sum = sum + p;
      }
      leaf.mean = sum * (1.0 / key_count);
      for (std::uint32_t k = key_first; k < key_first + key_count; ++k)
        leaf.reach = std::max(leaf.reach, Norm(keys_[k] - leaf.mean));
      leaf.reach *= 1 + 1e-12;
    }
    nodes_.push_back(n);
    leaves_.push_back(leaf);
    return idx;
  }

  // Builds the subtree of one cell; -1 when the cell misses the solid.
  std::int32_t Build(const Vec3& lo, double edge, const std::vector<std::uint32_t>& candidates) {
    const Vec3 hi = lo + Vec3{edge, edge, edge};
    std::vector<std::uint32_t> tris;
    for (std::uint32_t t : candidates) {
      if (TriBoxOverlap(tris_[t], lo, hi)) tris.push_back(t);
    }
    const Vec3 centre = lo + Vec3{edge, edge, edge} * 0.5;
    const bool finest = edge <= h_ * 1.0001;
    if (tris.empty()) {
      // No surface in the cell: wholly inside or wholly outside.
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
    std::int32_t kids[8];
    int kid_count = 0;
    const double half = edge * 0.5;
    for (int i = 0; i < 8; ++i) {
      const Vec3 clo = lo + Vec3{(i & 1) * half, ((i >> 1) & 1) * half, ((i >> 2) & 1) * half};
      const std::int32_t k = Build(clo, half, tris);
      if (k >= 0) kids[kid_count++] = k;
    }
    if (kid_count == 0) return -1;
    const auto idx = static_cast<std::int32_t>(nodes_.size());
    Node n;
    n.child_first = static_cast<std::uint32_t>(children_.size());
    n.child_count = static_cast<std::uint32_t>(kid_count);
    n.bmin = nodes_[static_cast<std::size_t>(kids[0])].bmin;
    n.bmax = nodes_[static_cast<std::size_t>(kids[0])].bmax;
    for (int i = 0; i < kid_count; ++i) {
      const Node& k = nodes_[static_cast<std::size_t>(kids[i])];
      n.bmin = {std::min(n.bmin.x, k.bmin.x), std::min(n.bmin.y, k.bmin.y), std::min(n.bmin.z, k.bmin.z)};
      n.bmax = {std::max(n.bmax.x, k.bmax.x), std::max(n.bmax.y, k.bmax.y), std::max(n.bmax.z, k.bmax.z)};
      children_.push_back(static_cast<std::uint32_t>(kids[i]));
    }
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
  std::vector<double> leaf_weight_;
  std::size_t uncovered_total_ = 0;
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

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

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

namespace {

// Leaves of the tree that none of the (µm) spheres contains whole.
std::size_t UncoveredLeaves(const CellTree& tree, const std::vector<core::SphereUm>& spheres) {
  std::vector<char> ok(tree.leaf_count(), 0);
  for (const auto& s : spheres) {
    for (std::uint32_t l : tree.Leaves(tree.CoverList(SphereGrid::Centre(s), s.radius_um / kUmPerMetre))) ok[l] = 1;
  }
  return static_cast<std::size_t>(std::count(ok.begin(), ok.end(), 0));
}

}  // namespace

std::size_t CertificateGaps(const LinkGeometry& g, const std::vector<core::SphereUm>& spheres, double cell_m) {
  if (g.empty()) return 0;
  const CellTree tree(g, cell_m);
  return UncoveredLeaves(tree, spheres);
}

CoverResult CoverLink(const LinkGeometry& g, const CoverOptions& o) {
  CoverResult result;
  if (g.empty()) return result;
  const double accuracy = o.accuracy_m;
  const double h = o.cell_m > 0 ? o.cell_m : accuracy / 2;
  const double spacing = o.candidate_m > 0 ? o.candidate_m : accuracy / 3;

  // Refuse sizes that would exhaust memory rather than crash: the cell
  // count grows with surface / h^2, the candidate lattice with volume / s^3.
  {
    double area = 0;
    for (const Part& p : g.parts()) area += p.SurfaceArea();
    const Aabb b = g.Bounds();
    const Vec3 e = b.max - b.min;
    const double surface_cells = area / (h * h);
    const double lattice = (e.x / spacing + 1) * (e.y / spacing + 1) * (e.z / spacing + 1);
    if (surface_cells > kMaxSurfaceCells || lattice > kMaxLatticePoints) {
      char msg[256];
      std::snprintf(msg, sizeof msg,
                    "geometry of %.1f m^2 surface in a %.1f x %.1f x %.1f m box at %.3f m accuracy would need about "
                    "%.3g cells and %.3g candidate points (limits %.3g and %.3g); use a coarser accuracy",
                    area, e.x, e.y, e.z, accuracy, surface_cells, lattice, kMaxSurfaceCells, kMaxLatticePoints);
      throw ToolError(o.file, o.label, msg);
    }
  }

  const auto t0 = Clock::now();
  CellTree tree(g, h);
  result.certificate_cells = tree.leaf_count();
  result.certificate_points = tree.point_count();
  Progress(o, "%.2f s: %.0f certificate cells", Seconds(t0), double(tree.leaf_count()));

  // Candidate centres: a lattice inside the solid, plus, where the lattice
  // misses a thin part, the centres of surface cells that are inside.
  std::vector<Candidate> cands;
  const double a_eff = accuracy - kRoundingBudgetM;
  {
    const Aabb b = g.Bounds();
    const int nx = static_cast<int>((b.max.x - b.min.x) / spacing) + 1;
    const int ny = static_cast<int>((b.max.y - b.min.y) / spacing) + 1;
    const int nz = static_cast<int>((b.max.z - b.min.z) / spacing) + 1;
    std::vector<char> has(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz),
                          0);
    auto lattice = [&](const Vec3& p) -> long {
      const int x = static_cast<int>(std::floor((p.x - b.min.x) / spacing));
      const int y = static_cast<int>(std::floor((p.y - b.min.y) / spacing));
      const int z = static_cast<int>(std::floor((p.z - b.min.z) / spacing));
      if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return -1;
      return (static_cast<long>(z) * ny + y) * nx + x;
    };
    std::vector<double> rad(has.size(), -1.0);
    auto at = [&](int x, int y, int z) {
      return (static_cast<std::size_t>(z) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y)) *
                 static_cast<std::size_t>(nx) +
             static_cast<std::size_t>(x);
    };
    auto point = [&](int x, int y, int z) {
      return b.min + Vec3{(x + 0.5) * spacing, (y + 0.5) * spacing, (z + 0.5) * spacing};
    };
    for (int z = 0; z < nz; ++z) {
      for (int y = 0; y < ny; ++y) {
        for (int x = 0; x < nx; ++x) {
          const double d = g.Depth(point(x, y, z));
          if (d > 0) rad[at(x, y, z)] = std::min(d + a_eff, kMaxRadiusM);
        }
      }
    }
    // A candidate whose ball lies inside a neighbour's ball (|c_i - c_j| +
    // r_i <= r_j, within a small tolerance) is never a better choice: the
    // depth grows at slope 1 away from the nearest face, so this keeps only
    // centres near the medial axis, where the useful spheres are.
    const double tol = o.dominance_tolerance_m >= 0 ? o.dominance_tolerance_m : 0.05 * spacing;
    for (int z = 0; z < nz; ++z) {
      for (int y = 0; y < ny; ++y) {
        for (int x = 0; x < nx; ++x) {
          const double r = rad[at(x, y, z)];
          if (r <= 0) continue;
          has[at(x, y, z)] = 1;
          bool dominated = false;
          for (int dz = -1; dz <= 1 && !dominated; ++dz) {
            for (int dy = -1; dy <= 1 && !dominated; ++dy) {
              for (int dx = -1; dx <= 1 && !dominated; ++dx) {
                const int u = x + dx, v = y + dy, w = z + dz;
                if ((dx | dy | dz) == 0 || u < 0 || v < 0 || w < 0 || u >= nx || v >= ny || w >= nz) continue;
                const double rn = rad[at(u, v, w)];
                dominated = rn > 0 && spacing * std::sqrt(double(dx * dx + dy * dy + dz * dz)) + r <= rn + tol;
              }
            }
          }
          if (!dominated) cands.push_back({point(x, y, z), r});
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
  Progress(o, "%.2f s: %.0f candidate centres", Seconds(t0), double(cands.size()));

  // Each candidate's cover, computed once; weights from how many candidates
  // cover each cell.
  std::vector<std::vector<std::uint32_t>> lists(cands.size());
  {
    const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        for (std::size_t i = t; i < cands.size(); i += threads)
          lists[i] = tree.CoverList(cands[i].c, cands[i].r - kMarginM);
      });
    }
    for (auto& th : pool) th.join();
  }
  tree.SetWeights(lists, o.weight_power);
  Progress(o, "%.2f s: candidate covers listed", Seconds(t0));

  // Lazy greedy: gains only fall as cells get covered, so a stale gain is an
  // upper bound and the best candidate is found by re-evaluating the top.
  using Entry = std::pair<double, std::uint32_t>;  // gain, candidate
  std::priority_queue<Entry> heap;
  for (std::uint32_t i = 0; i < cands.size(); ++i) {
    const double gain = tree.Gain(lists[i]);
    if (gain > 0) heap.push({gain, i});
  }
  std::vector<Candidate> chosen;
  std::vector<std::uint32_t> chosen_list;  // index into `lists` of each chosen sphere's cover
  while (!heap.empty() && tree.uncovered() > 0) {
    const Entry top = heap.top();
    heap.pop();
    const double now = tree.Gain(lists[top.second]);
    if (!(now > 0)) continue;
    if (!heap.empty() && now < heap.top().first) {
      heap.push({now, top.second});
      continue;
    }
    if (tree.Mark(lists[top.second], static_cast<std::int32_t>(chosen.size())) == 0) continue;
    chosen.push_back(cands[top.second]);
    chosen_list.push_back(top.second);
  }
  Progress(o, "%.2f s: greedy chose %.0f spheres", Seconds(t0), double(chosen.size()));

  // Cells no candidate reaches (tiny features between lattice points): a
  // sphere of their own around their points.
  for (std::uint32_t leaf : tree.UncoveredLeaves()) {
    Vec3 c;
    double r;
    tree.LeafBall(leaf, c, r);
    if (tree.Covered(leaf)) continue;  // an earlier fallback sphere took it
    chosen.push_back({c, r + 2 * kMarginM});
    chosen_list.push_back(static_cast<std::uint32_t>(lists.size()));
    lists.push_back(tree.CoverList(c, r + kMarginM));
    tree.Mark(lists.back(), static_cast<std::int32_t>(chosen.size() - 1));
    ++result.fallback_spheres;
  }

  // Remove spheres whose every cell another sphere also covers, smallest
  // contribution first.
  {
    std::vector<std::vector<std::uint32_t>> covers(chosen.size());
    std::vector<std::uint32_t> count(tree.leaf_count(), 0);
    for (std::size_t s = 0; s < chosen.size(); ++s) {
      covers[s] = tree.Leaves(lists[chosen_list[s]]);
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
  result.uncovered_cells = UncoveredLeaves(tree, result.spheres);

  Progress(o, "%.2f s: pruned and certified", Seconds(t0));
  result.beta_bound_m = BetaBound(g, result.spheres);
  result.beta_sampled_m = SampledBeta(g, result.spheres, 256);

  // Independent check: dense samples of the true surface and interior.
  std::vector<Vec3> samples = g.SampleSurface(std::min(h / 2, accuracy / 8));
  const std::vector<Vec3> inside = SampleInterior(g, h);
  samples.insert(samples.end(), inside.begin(), inside.end());
  result.samples = samples.size();
  result.coverage_gap_m = CoverageGap(result.spheres, samples);
  Progress(o, "%.2f s: %.0f spheres, beta <= %.4f m", Seconds(t0), double(result.spheres.size()), result.beta_bound_m);
  return result;
}

}  // namespace tools::machine
