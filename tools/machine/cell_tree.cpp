#include "tools/machine/cell_tree.hpp"

#include <algorithm>
#include <cmath>

#include "tools/machine/triangle_clip.hpp"

namespace tools::machine {
namespace {

constexpr int kLevels = 3;  // root cells are 2^3 finest cells across

double Coord(const Vec3& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

double Dist2(const Vec3& a, const Vec3& b) { return Dot(a - b, a - b); }

// Both tests use the tight box of the points, not the cell: near the
// surface most of a cell is outside the solid and has no points.
double Near2(const CellTree::Node& n, const Vec3& c) {
  double d = 0;
  for (int a = 0; a < 3; ++a) {
    const double lo = Coord(n.bmin, a), hi = Coord(n.bmax, a), v = Coord(c, a);
    const double e = v < lo ? lo - v : v > hi ? v - hi : 0;
    d += e * e;
  }
  return d;
}

double FarCorner2(const CellTree::Node& n, const Vec3& c) {
  double d = 0;
  for (int a = 0; a < 3; ++a) {
    const double lo = Coord(n.bmin, a), hi = Coord(n.bmax, a), v = Coord(c, a);
    const double e = std::max(std::fabs(v - lo), std::fabs(v - hi));
    d += e * e;
  }
  return d;
}

}  // namespace

CellTree::CellTree(const LinkGeometry& g, double h, const std::vector<AccuracyRegion>& regions)
    : g_(g), h_(h), regions_(regions) {
  const mesh::Aabb b = g.Bounds();
  root_edge_ = h * (1 << kLevels);
  origin_ = b.min - Vec3{h * 0.5, h * 0.5, h * 0.5};
  const Vec3 ext = b.max - origin_;
  nx_ = std::max(1, static_cast<int>(std::ceil(ext.x / root_edge_ + 1e-9)));
  ny_ = std::max(1, static_cast<int>(std::ceil(ext.y / root_edge_ + 1e-9)));
  nz_ = std::max(1, static_cast<int>(std::ceil(ext.z / root_edge_ + 1e-9)));
  CollectTriangles();
  BuildRoots(BinTrianglesByRoot());
  LinkParentsAndCountLeaves();
}

void CellTree::CollectTriangles() {
  for (const auto& poly : g_.OuterPolyhedra()) {
    for (const mesh::Triangle& t : poly) {
      SurfaceTriangle tri{t.a, t.b, t.c, Cross(t.b - t.a, t.c - t.a), {}};
      if (Dot(tri.n, tri.n) == 0) continue;  // no area: its edges belong to neighbours
      tri.box.min = {std::min({t.a.x, t.b.x, t.c.x}), std::min({t.a.y, t.b.y, t.c.y}), std::min({t.a.z, t.b.z, t.c.z})};
      tri.box.max = {std::max({t.a.x, t.b.x, t.c.x}), std::max({t.a.y, t.b.y, t.c.y}), std::max({t.a.z, t.b.z, t.c.z})};
      tris_.push_back(tri);
    }
  }
}

// Each root cell's list of the triangles whose box meets it.
std::vector<std::vector<std::uint32_t>> CellTree::BinTrianglesByRoot() const {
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
  return bins;
}

void CellTree::BuildRoots(const std::vector<std::vector<std::uint32_t>>& bins) {
  roots_.assign(bins.size(), -1);
  for (int z = 0; z < nz_; ++z) {
    for (int y = 0; y < ny_; ++y) {
      for (int x = 0; x < nx_; ++x) {
        const Vec3 lo = origin_ + Vec3{x * root_edge_, y * root_edge_, z * root_edge_};
        roots_[RootIndex(x, y, z)] = Build(lo, root_edge_, bins[RootIndex(x, y, z)]);
      }
    }
  }
}

void CellTree::LinkParentsAndCountLeaves() {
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

std::size_t CellTree::point_count() const {
  std::size_t n = 0;
  for (const Leaf& l : leaves_) n += l.key_count == 0 ? 8 : l.key_count;
  return n;
}

std::vector<std::uint32_t> CellTree::CoverList(const Vec3& c, double rr) const {
  std::vector<std::uint32_t> out;
  ForRoots(c, rr, [&](std::uint32_t n) { ListAt(n, c, rr * rr, out); });
  return out;
}

std::vector<std::uint32_t> CellTree::Leaves(const std::vector<std::uint32_t>& list) const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t n : list) LeavesUnder(n, out);
  return out;
}

void CellTree::SetWeights(const std::vector<std::vector<std::uint32_t>>& lists, double power) {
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

double CellTree::Gain(const std::vector<std::uint32_t>& list) const {
  double total = 0;
  for (std::uint32_t n : list) {
    if (nodes_[n].uncovered > 0) total += std::max(0.0, nodes_[n].weight);
  }
  return total;
}

std::uint32_t CellTree::Mark(const std::vector<std::uint32_t>& list, std::int32_t sphere) {
  std::vector<std::uint32_t> hit;
  for (std::uint32_t n : list) UncoveredUnder(n, hit);
  for (std::uint32_t leaf : hit) {
    covered_by_[leaf] = sphere;
    AddUp(leaves_[leaf].node, -leaf_weight_[leaf]);
  }
  uncovered_total_ -= hit.size();
  return static_cast<std::uint32_t>(hit.size());
}

std::vector<std::uint32_t> CellTree::UncoveredLeaves() const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < leaves_.size(); ++i) {
    if (covered_by_[i] < 0) out.push_back(i);
  }
  return out;
}

bool CellTree::LeafCovered(std::uint32_t leaf, const Vec3& c, double rr2) const {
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

void CellTree::LeafBall(std::uint32_t leaf, Vec3& centre, double& radius) const {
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

void CellTree::RootRange(const Vec3& lo, const Vec3& hi, int* r0, int* r1) const {
  const int n[3] = {nx_, ny_, nz_};
  for (int a = 0; a < 3; ++a) {
    r0[a] = std::clamp(static_cast<int>(std::floor((Coord(lo, a) - Coord(origin_, a)) / root_edge_)), 0, n[a] - 1);
    r1[a] = std::clamp(static_cast<int>(std::floor((Coord(hi, a) - Coord(origin_, a)) / root_edge_)), 0, n[a] - 1);
  }
}

template <class F>
void CellTree::ForRoots(const Vec3& c, double rr, F&& f) const {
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

void CellTree::AddUp(std::uint32_t node, double w) {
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

void CellTree::ListAt(std::uint32_t i, const Vec3& c, double rr2, std::vector<std::uint32_t>& out) const {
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

void CellTree::LeavesUnder(std::uint32_t i, std::vector<std::uint32_t>& out) const {
  const Node& n = nodes_[i];
  if (n.leaf >= 0) {
    out.push_back(static_cast<std::uint32_t>(n.leaf));
    return;
  }
  for (std::uint32_t k = 0; k < n.child_count; ++k) LeavesUnder(children_[n.child_first + k], out);
}

void CellTree::UncoveredUnder(std::uint32_t i, std::vector<std::uint32_t>& out) const {
  const Node& n = nodes_[i];
  if (n.uncovered == 0) return;
  if (n.leaf >= 0) {
    out.push_back(static_cast<std::uint32_t>(n.leaf));
    return;
  }
  for (std::uint32_t k = 0; k < n.child_count; ++k) UncoveredUnder(children_[n.child_first + k], out);
}

std::int32_t CellTree::NewLeaf(const Vec3& lo, double edge, std::uint32_t key_first, std::uint32_t key_count) {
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

std::int32_t CellTree::Build(const Vec3& lo, double edge, const std::vector<std::uint32_t>& candidates) {
  const Vec3 hi = lo + Vec3{edge, edge, edge};
  std::vector<std::uint32_t> tris;
  for (std::uint32_t t : candidates) {
    if (TriBoxOverlap(tris_[t], lo, hi)) tris.push_back(t);
  }
  const Vec3 centre = lo + Vec3{edge, edge, edge} * 0.5;
  const bool finest = edge <= LocalCellEdgeM(regions_, lo, edge, h_) * 1.0001;
  if (tris.empty()) {
    // No surface in the cell: wholly inside or wholly outside.
    if (!g_.MaybeInsideOuter(centre)) return -1;
    // Inside: keep cells small near the surface, where spheres are small.
    if (finest || g_.Depth(centre) >= 1.5 * edge) return NewLeaf(lo, edge, 0, 0);
  } else if (finest) {
    return BuildFinestSurfaceLeaf(lo, edge, tris);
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
  return NewInnerNode(kids, kid_count);
}

// A finest cell the surface crosses: its corners that are inside, and the
// surface triangles clipped to it.
std::int32_t CellTree::BuildFinestSurfaceLeaf(const Vec3& lo, double edge, const std::vector<std::uint32_t>& tris) {
  const Vec3 hi = lo + Vec3{edge, edge, edge};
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
    const int n = ClipTriangleToBox(tris_[t], lo, hi, poly);
    for (int k = 0; k < n; ++k) keys_.push_back(poly[k]);
  }
  const auto count = static_cast<std::uint32_t>(keys_.size()) - first;
  if (count == 0) return -1;
  return NewLeaf(lo, edge, first, count);
}

std::int32_t CellTree::NewInnerNode(const std::int32_t* kids, int kid_count) {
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

}  // namespace tools::machine
