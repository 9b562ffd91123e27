#include "tools/site/mesh_repair.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <tuple>
#include <unordered_map>

namespace tools::site {
namespace {

using detail::IndexedTriangle;

struct CellHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::int64_t v : c) h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

// Snaps every corner onto the first earlier vertex within tol (a grid of
// tol-sized cells finds the candidates), so no vertex moves more than tol.
class Welder {
 public:
  // Below a nanometre (or not a number): exact matches only, and the cell
  // coordinates below stay far inside int64.
  Welder(double tol, RepairReport& report) : tol_(tol >= 1e-9 ? tol : 0), report_(report) {}

  std::size_t Id(const Vec3& p) {
    const auto exact = exact_.find(std::make_tuple(p.x, p.y, p.z));
    if (exact != exact_.end()) return exact->second;
    ++report_.input_vertices;
    std::size_t id = vertices_.size();
    bool merged = false;
    if (tol_ > 0) {
      const auto c = Cell(p);
      for (std::int64_t dx = -1; dx <= 1 && !merged; ++dx) {
        for (std::int64_t dy = -1; dy <= 1 && !merged; ++dy) {
          for (std::int64_t dz = -1; dz <= 1 && !merged; ++dz) {
            const auto it = cells_.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == cells_.end()) continue;
            for (std::size_t v : it->second) {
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
      if (!merged) cells_[c].push_back(id);
    }
    if (merged) {
      ++report_.welded_vertices;
    } else {
      vertices_.push_back(p);
    }
    exact_.emplace(std::make_tuple(p.x, p.y, p.z), id);
    return id;
  }
  const std::vector<Vec3>& vertices() const { return vertices_; }

 private:
  std::array<std::int64_t, 3> Cell(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x / tol_)), static_cast<std::int64_t>(std::floor(p.y / tol_)),
            static_cast<std::int64_t>(std::floor(p.z / tol_))};
  }

  double tol_;
  RepairReport& report_;
  std::vector<Vec3> vertices_;
  std::map<std::tuple<double, double, double>, std::size_t> exact_;
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::size_t>, CellHash> cells_;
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
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> edges;
  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) edges[EdgeKey(tris[t].v[k], tris[t].v[(k + 1) % 3])].push_back(t);
  }
  struct Neighbour {
    std::uint32_t tri;
    std::uint64_t edge;
  };
  std::vector<std::vector<Neighbour>> neighbours(tris.size());
  for (const auto& [key, list] : edges) {
    if (list.size() > 2) ++r.non_manifold_edges;
    if (list.size() != 2) continue;  // a border, or no orientation to agree on
    neighbours[list[0]].push_back({list[1], key});
    neighbours[list[1]].push_back({list[0], key});
  }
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
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> seen;  // smallest edge -> triangles, for duplicates
  for (const mesh::Triangle& t : m.triangles) {
    IndexedTriangle it{{welder.Id(t.a), welder.Id(t.b), welder.Id(t.c)}};
    const auto& v = welder.vertices();
    if (it.v[0] == it.v[1] || it.v[1] == it.v[2] || it.v[2] == it.v[0] ||
        detail::ExactlyCollinear(v[it.v[0]], v[it.v[1]], v[it.v[2]])) {
      ++r.degenerate;
      out.slivers.push_back({v[it.v[0]], v[it.v[1]], v[it.v[2]]});
      continue;
    }
    std::array<std::size_t, 3> sorted{it.v[0], it.v[1], it.v[2]};
    std::sort(sorted.begin(), sorted.end());
    auto& same = seen[EdgeKey(sorted[0], sorted[1])];
    const bool dup = std::any_of(same.begin(), same.end(), [&](std::uint32_t o) {
      std::array<std::size_t, 3> s{tris[o].v[0], tris[o].v[1], tris[o].v[2]};
      std::sort(s.begin(), s.end());
      return s == sorted;
    });
    if (dup) {
      ++r.duplicates;
      continue;
    }
    same.push_back(static_cast<std::uint32_t>(tris.size()));
    tris.push_back(it);
  }
  const auto& verts = welder.vertices();
  r.components = Orient(verts, tris, r);
  for (const auto& t : tris) out.surface.push_back({verts[t.v[0]], verts[t.v[1]], verts[t.v[2]]});
  detail::CloseHoles(verts, tris, out);
  return out;
}

}  // namespace tools::site
