#include "tools/machine/greedy_cover.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <thread>
#include <utility>

#include "tools/machine/coverage_checks.hpp"

namespace tools::machine {
namespace {

constexpr double kMaxRadiusM = 0.98 * core::kMaxSphereRadiusUm / kUmPerMetre;

// The candidate lattice over the link's box: points at cell centres.
struct Lattice {
  Lattice(const mesh::Aabb& box, double spacing_m)
      : b(box),
        spacing(spacing_m),
        nx(static_cast<int>((b.max.x - b.min.x) / spacing) + 1),
        ny(static_cast<int>((b.max.y - b.min.y) / spacing) + 1),
        nz(static_cast<int>((b.max.z - b.min.z) / spacing) + 1) {}

  std::size_t size() const {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  }
  std::size_t At(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(x);
  }
  Vec3 Point(int x, int y, int z) const {
    return b.min + Vec3{(x + 0.5) * spacing, (y + 0.5) * spacing, (z + 0.5) * spacing};
  }
  // The lattice cell holding p; -1 outside the lattice.
  long CellOf(const Vec3& p) const {
    const int x = static_cast<int>(std::floor((p.x - b.min.x) / spacing));
    const int y = static_cast<int>(std::floor((p.y - b.min.y) / spacing));
    const int z = static_cast<int>(std::floor((p.z - b.min.z) / spacing));
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return -1;
    return (static_cast<long>(z) * ny + y) * nx + x;
  }
  bool Contains(int x, int y, int z) const { return x >= 0 && y >= 0 && z >= 0 && x < nx && y < ny && z < nz; }

  mesh::Aabb b;
  double spacing;
  int nx, ny, nz;
};

// How a candidate's radius follows from its centre and depth.
struct RadiusRule {
  double accuracy_m;
  const std::vector<AccuracyRegion>& regions;
  double margin_m;
  double operator()(const Vec3& c, double d) const {
    return std::min(d + AllowedExcessM(regions, c, d, accuracy_m, margin_m), kMaxRadiusM);
  }
};

// Each lattice point's candidate radius; -1 outside the solid.
std::vector<double> LatticeRadii(const LinkGeometry& g, const Lattice& l, const RadiusRule& radius) {
  std::vector<double> rad(l.size(), -1.0);
  for (int z = 0; z < l.nz; ++z) {
    for (int y = 0; y < l.ny; ++y) {
      for (int x = 0; x < l.nx; ++x) {
        const Vec3 p = l.Point(x, y, z);
        const double d = g.Depth(p);
        if (d > 0) rad[l.At(x, y, z)] = radius(p, d);
      }
    }
  }
  return rad;
}

// A candidate whose ball lies inside a neighbour's ball (|c_i - c_j| + r_i
// <= r_j, within a small tolerance) is never a better choice: the depth
// grows at slope 1 away from the nearest face, so this keeps only centres
// near the medial axis, where the useful spheres are.
bool Dominated(const Lattice& l, const std::vector<double>& rad, int x, int y, int z, double tol) {
  const double r = rad[l.At(x, y, z)];
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int u = x + dx, v = y + dy, w = z + dz;
        if ((dx | dy | dz) == 0 || !l.Contains(u, v, w)) continue;
        const double rn = rad[l.At(u, v, w)];
        if (rn > 0 && l.spacing * std::sqrt(double(dx * dx + dy * dy + dz * dz)) + r <= rn + tol) return true;
      }
    }
  }
  return false;
}

// The undominated candidates of one lattice; `has` marks its points inside.
void AddLatticeCandidates(const LinkGeometry& g, const Lattice& l, const RadiusRule& radius, double tol,
                          std::vector<Candidate>& cands, std::vector<char>* has) {
  const std::vector<double> rad = LatticeRadii(g, l, radius);
  if (has != nullptr) has->assign(l.size(), 0);
  for (int z = 0; z < l.nz; ++z) {
    for (int y = 0; y < l.ny; ++y) {
      for (int x = 0; x < l.nx; ++x) {
        const double r = rad[l.At(x, y, z)];
        if (r <= 0) continue;
        if (has != nullptr) (*has)[l.At(x, y, z)] = 1;
        if (!Dominated(l, rad, x, y, z, tol)) cands.push_back({l.Point(x, y, z), r});
      }
    }
  }
}

// Around a finer region: lattices of spacing accuracy/6, ×3 per level up to
// the link's spacing, each over the region's box grown by 12 spacings (where
// spheres of that size are still held back by the region).
void AddRegionLattices(const LinkGeometry& g, const AccuracyRegion& region, double spacing_m, const RadiusRule& radius,
                       double tol_fraction, std::vector<Candidate>& cands) {
  const mesh::Aabb link = g.Bounds();
  for (double s = region.accuracy_m / 6; s < spacing_m * 0.999; s *= 3) {
    const mesh::Aabb rb = region.box.Bounds();
    const Vec3 grow{12 * s, 12 * s, 12 * s};
    mesh::Aabb b{rb.min - grow, rb.max + grow};
    b.min = {std::max(b.min.x, link.min.x), std::max(b.min.y, link.min.y), std::max(b.min.z, link.min.z)};
    b.max = {std::min(b.max.x, link.max.x), std::min(b.max.y, link.max.y), std::min(b.max.z, link.max.z)};
    if (b.min.x >= b.max.x || b.min.y >= b.max.y || b.min.z >= b.max.z) continue;
    AddLatticeCandidates(g, Lattice(b, s), radius, tol_fraction * s, cands, nullptr);
  }
}

}  // namespace

std::vector<Candidate> CandidateCentres(const LinkGeometry& g, const CellTree& tree, double spacing_m,
                                        double accuracy_m, double dominance_tolerance_m,
                                        const std::vector<AccuracyRegion>& regions, double margin_m) {
  std::vector<Candidate> cands;
  const RadiusRule radius{accuracy_m, regions, margin_m};
  const Lattice l(g.Bounds(), spacing_m);
  std::vector<char> has;
  AddLatticeCandidates(g, l, radius, dominance_tolerance_m, cands, &has);
  for (const AccuracyRegion& region : regions) {
    if (region.accuracy_m >= accuracy_m) continue;
    AddRegionLattices(g, region, spacing_m, radius, dominance_tolerance_m / spacing_m, cands);
  }
  // Thin parts the lattice misses: the surface cells' own centres.
  for (std::uint32_t i = 0; i < tree.leaf_count(); ++i) {
    if (tree.leaves()[i].key_count == 0) continue;
    Vec3 c;
    double r;
    tree.LeafBall(i, c, r);
    const long k = l.CellOf(c);
    if (k < 0 || has[static_cast<std::size_t>(k)]) continue;
    const double d = g.Depth(c);
    if (d <= 0) continue;
    cands.push_back({c, radius(c, d)});
    has[static_cast<std::size_t>(k)] = 1;
  }
  return cands;
}

CoverLists ListCovers(const CellTree& tree, const std::vector<Candidate>& cands) {
  CoverLists lists(cands.size());
  const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (std::size_t i = t; i < cands.size(); i += threads)
        lists[i] = tree.CoverList(cands[i].c, cands[i].r - kCoverMarginM);
    });
  }
  for (auto& th : pool) th.join();
  return lists;
}

// Gains only fall as cells get covered, so a stale gain is an upper bound
// and the best candidate is found by re-evaluating the top.
Selection GreedySelect(CellTree& tree, const std::vector<Candidate>& cands, const CoverLists& lists) {
  using Entry = std::pair<double, std::uint32_t>;  // gain, candidate
  std::priority_queue<Entry> heap;
  for (std::uint32_t i = 0; i < cands.size(); ++i) {
    const double gain = tree.Gain(lists[i]);
    if (gain > 0) heap.push({gain, i});
  }
  Selection chosen;
  while (!heap.empty() && tree.uncovered() > 0) {
    const Entry top = heap.top();
    heap.pop();
    const double now = tree.Gain(lists[top.second]);
    if (!(now > 0)) continue;
    if (!heap.empty() && now < heap.top().first) {
      heap.push({now, top.second});
      continue;
    }
    if (tree.Mark(lists[top.second], static_cast<std::int32_t>(chosen.spheres.size())) == 0) continue;
    chosen.spheres.push_back(cands[top.second]);
    chosen.cover.push_back(top.second);
  }
  return chosen;
}

std::size_t AddFallbackSpheres(CellTree& tree, Selection& chosen, CoverLists& lists) {
  std::size_t added = 0;
  for (std::uint32_t leaf : tree.UncoveredLeaves()) {
    Vec3 c;
    double r;
    tree.LeafBall(leaf, c, r);
    if (tree.Covered(leaf)) continue;  // an earlier fallback sphere took it
    chosen.spheres.push_back({c, r + 2 * kCoverMarginM});
    chosen.cover.push_back(static_cast<std::uint32_t>(lists.size()));
    lists.push_back(tree.CoverList(c, r + kCoverMarginM));
    tree.Mark(lists.back(), static_cast<std::int32_t>(chosen.spheres.size() - 1));
    ++added;
  }
  return added;
}

void PruneRedundant(const CellTree& tree, const CoverLists& lists, Selection& chosen) {
  const std::size_t n = chosen.spheres.size();
  std::vector<std::vector<std::uint32_t>> covers(n);
  std::vector<std::uint32_t> count(tree.leaf_count(), 0);
  for (std::size_t s = 0; s < n; ++s) {
    covers[s] = tree.Leaves(lists[chosen.cover[s]]);
    for (std::uint32_t l : covers[s]) ++count[l];
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return covers[a].size() != covers[b].size() ? covers[a].size() < covers[b].size() : a < b;
  });
  std::vector<char> keep(n, 1);
  for (std::size_t s : order) {
    bool redundant = true;
    for (std::uint32_t l : covers[s]) redundant = redundant && count[l] >= 2;
    if (!redundant) continue;
    keep[s] = 0;
    for (std::uint32_t l : covers[s]) --count[l];
  }
  Selection kept;
  for (std::size_t s = 0; s < n; ++s) {
    if (!keep[s]) continue;
    kept.spheres.push_back(chosen.spheres[s]);
    kept.cover.push_back(chosen.cover[s]);
  }
  chosen = std::move(kept);
}

core::SphereUm RoundOutwards(const Vec3& c, double r) {
  auto um = [](double m) { return static_cast<std::int32_t>(std::llround(m * kUmPerMetre)); };
  // ceil, plus 2 µm: covers the <= 0.87 µm the centre moved, and then some.
  const auto r_um = static_cast<std::int32_t>(std::ceil(r * kUmPerMetre)) + 2;
  return {{um(c.x), um(c.y), um(c.z)}, r_um};
}

}  // namespace tools::machine
