#include "tools/site/mesh_repair.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <unordered_map>

namespace tools::site {
namespace {

using detail::IndexedTriangle;

constexpr std::uint32_t kNone = 0xffffffffu;

struct CellHash {
  template <typename Int>
  std::size_t operator()(const std::array<Int, 3>& c) const {
    std::uint64_t h = 1469598103934665603ull;
    for (Int v : c) {
      std::uint64_t x = static_cast<std::uint64_t>(v);
      x ^= x >> 33;  // mix every bit in: coordinates differ mostly in low mantissa bits
      x *= 0xff51afd7ed558ccdull;
      x ^= x >> 33;
      h = (h ^ x) * 1099511628211ull;
    }
    return static_cast<std::size_t>(h);
  }
};

// Snaps every corner onto an earlier vertex within tol (a grid of
// 2 tol cells finds the candidates), so no vertex moves more than tol.
class Welder {
 public:
  // Below a nanometre (or not a number): exact matches only, and the cell
  // coordinates below stay far inside int64.
  Welder(double tol, RepairReport& report) : tol_(tol >= 1e-9 ? tol : 0), report_(report) {}

  std::size_t Id(const Vec3& p) {
    const auto bits = Bits(p);
    const auto exact = exact_.find(bits);
    if (exact != exact_.end()) return exact->second;
    ++report_.input_vertices;
    std::size_t id = vertices_.size();
    bool merged = false;
    if (tol_ > 0) {
      // Cells are 2 tol wide, so the ball of radius tol around p touches at
      // most two along each axis.
      const auto lo = Cell(p - Vec3{tol_, tol_, tol_}), hi = Cell(p + Vec3{tol_, tol_, tol_});
      for (std::int64_t x = lo[0]; x <= hi[0] && !merged; ++x) {
        for (std::int64_t y = lo[1]; y <= hi[1] && !merged; ++y) {
          for (std::int64_t z = lo[2]; z <= hi[2] && !merged; ++z) {
            const auto it = cells_.find({x, y, z});
            if (it == cells_.end()) continue;
            for (std::size_t v = it->second; v != kNoVertex; v = next_in_cell_[v]) {
              const double d = Norm(vertices_[v] - p);
              if (d <= tol_) {
                id = v;
                merged = true;
                report_.weld_shift_m = std::max(report_.weld_shift_m, d);
                break;
              }
            }
          }
        }
      }
      const auto c = Cell(p);
      if (!merged) {
        const auto [it, fresh] = cells_.try_emplace(c, id);
        next_in_cell_.push_back(fresh ? kNoVertex : it->second);
        it->second = id;
      }
    }
    if (merged) {
      ++report_.welded_vertices;
    } else {
      vertices_.push_back(p);
    }
    exact_.emplace(bits, id);
    return id;
  }
  const std::vector<Vec3>& vertices() const { return vertices_; }

 private:
  static constexpr std::size_t kNoVertex = static_cast<std::size_t>(-1);

  // -0 and +0 are one coordinate.
  static std::array<std::uint64_t, 3> Bits(const Vec3& p) {
    std::array<std::uint64_t, 3> b{};
    const double c[3] = {p.x + 0.0, p.y + 0.0, p.z + 0.0};
    for (int k = 0; k < 3; ++k) std::memcpy(&b[static_cast<std::size_t>(k)], &c[k], sizeof(double));
    return b;
  }

  std::array<std::int64_t, 3> Cell(const Vec3& p) const {
    const double cell = 2 * tol_;
    return {static_cast<std::int64_t>(std::floor(p.x / cell)), static_cast<std::int64_t>(std::floor(p.y / cell)),
            static_cast<std::int64_t>(std::floor(p.z / cell))};
  }

  double tol_;
  RepairReport& report_;
  std::vector<Vec3> vertices_;
  std::unordered_map<std::array<std::uint64_t, 3>, std::size_t, CellHash> exact_;  // coordinate bits -> vertex
  std::unordered_map<std::array<std::int64_t, 3>, std::size_t, CellHash> cells_;   // cell -> its last vertex
  std::vector<std::size_t> next_in_cell_;                                          // per vertex, kNoVertex ends
};

std::uint64_t EdgeKey(std::size_t a, std::size_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
}

// Does the triangle run along a -> b (true) or b -> a?
bool Forward(const IndexedTriangle& t, std::size_t a, std::size_t b) {
  for (int k = 0; k < 3; ++k) {
    if (t.v[k] == a && t.v[(k + 1) % 3] == b) return true;
  }
  return false;
}

void Flip(IndexedTriangle& t) { std::swap(t.v[1], t.v[2]); }

// Drops every triangle on the same three vertices as an earlier one.
std::vector<IndexedTriangle> WithoutDuplicates(std::vector<IndexedTriangle> tris, RepairReport& r) {
  std::vector<std::pair<std::array<std::size_t, 3>, std::uint32_t>> keys(tris.size());
  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    keys[t] = {{tris[t].v[0], tris[t].v[1], tris[t].v[2]}, t};
    std::sort(keys[t].first.begin(), keys[t].first.end());
  }
  std::sort(keys.begin(), keys.end());
  std::vector<bool> dup(tris.size(), false);
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (keys[i].first == keys[i - 1].first) dup[keys[i].second] = true;  // sorted by index within a run
  }
  std::vector<IndexedTriangle> kept;
  kept.reserve(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    if (dup[t]) {
      ++r.duplicates;
    } else {
      kept.push_back(tris[t]);
    }
  }
  return kept;
}

// Turns the component (its triangles in `members`) outwards: positive
// volume about its centroid.
void TurnOutwards(const std::vector<Vec3>& verts, const std::vector<std::uint32_t>& members,
                  std::vector<IndexedTriangle>& tris, std::vector<bool>& flipped) {
  Vec3 g{};
  for (std::uint32_t t : members) g = g + verts[tris[t].v[0]] + verts[tris[t].v[1]] + verts[tris[t].v[2]];
  g = g * (1.0 / (3.0 * static_cast<double>(members.size())));
  double volume = 0;
  for (std::uint32_t t : members) {
    volume += Dot(verts[tris[t].v[0]] - g, Cross(verts[tris[t].v[1]] - g, verts[tris[t].v[2]] - g));
  }
  if (volume >= 0) return;
  for (std::uint32_t t : members) {
    Flip(tris[t]);
    flipped[t] = !flipped[t];
  }
}

// Orients each edge-connected component consistently (neighbours across a
// manifold edge run it in opposite directions), then outwards: positive
// volume about the component's centroid. Returns the component count.
std::size_t Orient(const std::vector<Vec3>& verts, std::vector<IndexedTriangle>& tris, RepairReport& r) {
  // Half-edges sorted by their undirected edge: a run of two is a manifold
  // edge, the two triangles' neighbourhood (at most three a triangle).
  std::vector<std::pair<std::uint64_t, std::uint32_t>> half;
  half.reserve(3 * tris.size());
  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) half.emplace_back(EdgeKey(tris[t].v[k], tris[t].v[(k + 1) % 3]), t);
  }
  std::sort(half.begin(), half.end());
  struct Neighbour {
    std::uint32_t tri = kNone;
    std::uint64_t edge = 0;
  };
  std::vector<std::array<Neighbour, 3>> neighbours(tris.size());
  auto add = [&](std::uint32_t t, std::uint32_t n, std::uint64_t key) {
    for (Neighbour& slot : neighbours[t]) {
      if (slot.tri == kNone) {
        slot = {n, key};
        return;
      }
    }
  };
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && half[j].first == half[i].first) ++j;
    if (j - i > 2) ++r.non_manifold_edges;
    if (j - i == 2 && half[i].second != half[i + 1].second) {  // else a border, or nothing to agree on
      add(half[i].second, half[i + 1].second, half[i].first);
      add(half[i + 1].second, half[i].second, half[i].first);
    }
    i = j;
  }
  std::vector<std::pair<std::uint64_t, std::uint32_t>>().swap(half);
  std::vector<std::int32_t> component(tris.size(), -1);
  std::vector<bool> flipped(tris.size(), false);
  std::size_t count = 0;
  std::vector<std::uint32_t> queue;
  for (std::uint32_t seed = 0; seed < tris.size(); ++seed) {
    if (component[seed] >= 0) continue;
    queue.assign(1, seed);
    component[seed] = static_cast<std::int32_t>(count);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::uint32_t t = queue[q];
      for (const Neighbour& nb : neighbours[t]) {
        if (nb.tri == kNone) break;
        const std::uint32_t n = nb.tri;
        const std::size_t a = static_cast<std::size_t>(nb.edge >> 32),
                          b = static_cast<std::size_t>(nb.edge & 0xffffffffu);
        const bool agrees = Forward(tris[t], a, b) != Forward(tris[n], a, b);
        if (component[n] < 0) {
          component[n] = static_cast<std::int32_t>(count);
          if (!agrees) {
            Flip(tris[n]);
            flipped[n] = !flipped[n];
          }
          queue.push_back(n);
        } else if (!agrees && n > t) {
          ++r.orientation_conflicts;
        }
      }
    }
    TurnOutwards(verts, queue, tris, flipped);
    ++count;
  }
  r.flipped = static_cast<std::size_t>(std::count(flipped.begin(), flipped.end(), true));
  return count;
}

std::string Metres(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v << " m";
  return s.str();
}

}  // namespace

std::string RepairReport::Summary() const {
  std::ostringstream s;
  s << input_triangles << " triangles, " << input_vertices << " vertices";
  if (!Changed() && non_manifold_edges == 0 && orientation_conflicts == 0) {
    s << "; closed and consistent, nothing repaired";
    return s.str();
  }
  s << "; repaired: " << welded_vertices << " vertices welded (tolerance " << Metres(weld_tolerance_m)
    << ", largest move " << Metres(weld_shift_m) << "), " << degenerate << " zero-area and " << duplicates
    << " duplicate triangles dropped, " << flipped << " triangles flipped, " << holes << " holes (" << hole_edges
    << " edges) capped";
  if (holes > 0) s << ", least flat hole " << Metres(hole_max_off_plane_m) << " off its plane";
  if (non_manifold_edges > 0) s << ", " << non_manifold_edges << " non-manifold edges";
  if (orientation_conflicts > 0) s << ", " << orientation_conflicts << " edges that no orientation can agree on";
  s << "; " << components << " components";
  return s.str();
}

RepairedMesh RepairMesh(const mesh::Mesh& m, double weld_m) {
  RepairedMesh out;
  RepairReport& r = out.report;
  r.input_triangles = m.triangles.size();
  r.weld_tolerance_m = weld_m;
  Welder welder(weld_m, r);
  std::vector<IndexedTriangle> tris;
  tris.reserve(m.triangles.size());
  for (const mesh::Triangle& t : m.triangles) {
    IndexedTriangle it{{welder.Id(t.a), welder.Id(t.b), welder.Id(t.c)}};
    const auto& v = welder.vertices();
    if (it.v[0] == it.v[1] || it.v[1] == it.v[2] || it.v[2] == it.v[0] ||
        detail::ExactlyCollinear(v[it.v[0]], v[it.v[1]], v[it.v[2]])) {
      ++r.degenerate;
      out.slivers.push_back({v[it.v[0]], v[it.v[1]], v[it.v[2]]});
      continue;
    }
    tris.push_back(it);
  }
  tris = WithoutDuplicates(std::move(tris), r);
  const auto& verts = welder.vertices();
  r.components = Orient(verts, tris, r);
  for (const auto& t : tris) out.surface.push_back({verts[t.v[0]], verts[t.v[1]], verts[t.v[2]]});
  detail::CloseHoles(verts, tris, out);
  return out;
}

}  // namespace tools::site
