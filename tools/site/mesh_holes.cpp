// Holes of a repaired mesh and the caps that close them.
//
// Every triangle is a directed cycle of edges; where two triangles run an
// edge in opposite directions the edge cancels. What is left over (the
// rims of holes, cracks, the odd edge of a non-manifold fan) has as many
// edges into each vertex as out of it, so it splits into closed cycles. A
// fan from each cycle's centroid, run the other way, cancels it: the
// surface plus the caps is then closed, and its winding number is an
// integer everywhere (mesh::WindingQuery computes it exactly).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "tools/site/mesh_repair.hpp"

namespace tools::site::detail {
namespace {

// Directed edges left uncancelled, as out-lists per vertex.
std::unordered_map<std::size_t, std::vector<std::size_t>> OpenEdges(const std::vector<IndexedTriangle>& tris,
                                                                    std::size_t& count) {
  // Each half-edge as (lo, hi) with +1 for lo->hi, -1 for hi->lo; sorted,
  // a run's sum is the edge's net direction.
  std::vector<std::pair<std::uint64_t, int>> half;
  half.reserve(3 * tris.size());
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) {
      const std::size_t u = t.v[k], v = t.v[(k + 1) % 3];
      half.emplace_back((static_cast<std::uint64_t>(std::min(u, v)) << 32) | std::max(u, v), u < v ? 1 : -1);
    }
  }
  std::sort(half.begin(), half.end());
  std::vector<std::pair<std::uint64_t, std::int64_t>> net;
  for (std::size_t i = 0; i < half.size();) {
    std::int64_t sum = 0;
    std::size_t j = i;
    for (; j < half.size() && half[j].first == half[i].first; ++j) sum += half[j].second;
    if (sum != 0) net.emplace_back(half[i].first, sum);
    i = j;
  }
  std::unordered_map<std::size_t, std::vector<std::size_t>> out;
  count = 0;
  for (const auto& [key, n] : net) {
    const std::size_t lo = static_cast<std::size_t>(key >> 32), hi = static_cast<std::size_t>(key & 0xffffffffu);
    for (std::int64_t i = 0; i < std::abs(n); ++i) {
      if (n > 0) {
        out[lo].push_back(hi);
      } else {
        out[hi].push_back(lo);
      }
      ++count;
    }
  }
  return out;
}

// The largest distance of the cycle's corners from the plane through their
// centroid with the cycle's (Newell) normal.
double OffPlane(const std::vector<Vec3>& pts, const Vec3& g) {
  Vec3 n{};
  for (std::size_t i = 0; i < pts.size(); ++i) n = n + Cross(pts[i] - g, pts[(i + 1) % pts.size()] - g);
  const double len = Norm(n);
  double worst = 0;
  for (const Vec3& p : pts) {
    worst = len > 0 ? std::max(worst, std::fabs(Dot(p - g, n)) / len) : std::max(worst, Norm(p - g));
  }
  return worst;
}

}  // namespace

void CloseHoles(const std::vector<Vec3>& vertices, const std::vector<IndexedTriangle>& tris, RepairedMesh& out) {
  RepairReport& r = out.report;
  auto open = OpenEdges(tris, r.hole_edges);
  // Walk each cycle: from a vertex with an open out-edge, follow out-edges
  // until back at the start (balanced in- and out-degrees guarantee it).
  std::vector<std::size_t> starts;
  for (const auto& [v, list] : open) starts.push_back(v);
  std::sort(starts.begin(), starts.end());  // the same caps whatever the hash order
  for (std::size_t start : starts) {
    while (!open.at(start).empty()) {
      std::vector<std::size_t> cycle{start};
      std::size_t at = start;
      do {
        auto& list = open.at(at);
        const std::size_t next = list.back();
        list.pop_back();
        at = next;
        if (at != start) cycle.push_back(at);
      } while (at != start && open.count(at) > 0 && !open.at(at).empty());
      std::vector<Vec3> pts;
      Vec3 g{};
      for (std::size_t v : cycle) {
        pts.push_back(vertices[v]);
        g = g + vertices[v];
      }
      g = g * (1.0 / static_cast<double>(pts.size()));
      for (std::size_t i = 0; i < pts.size(); ++i) out.caps.push_back({g, pts[(i + 1) % pts.size()], pts[i]});
      r.hole_max_off_plane_m = std::max(r.hole_max_off_plane_m, OffPlane(pts, g));
      ++r.holes;
    }
  }
}

}  // namespace tools::site::detail
