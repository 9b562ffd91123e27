#include "tools/site/fine_bricks.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tools/common/tool_error.hpp"
#include "tools/site/parallel.hpp"

namespace tools::site {

double DefaultFineVoxelM(double voxel_m) {
  const auto rho_um = static_cast<std::int64_t>(std::llround(voxel_m * 1e6));
  constexpr std::int64_t kTargetUm = 25000;  // 2.5 cm
  for (std::int64_t n = std::max<std::int64_t>(2, (rho_um + kTargetUm - 1) / kTargetUm); n <= 16; ++n) {
    if (rho_um % n == 0) return static_cast<double>(rho_um / n) * 1e-6;
  }
  return 0;
}

namespace detail {
namespace {

constexpr double kSafetyUm = 1;  // as the coarse codes: 1 µm below for rounding

std::uint8_t QuantiseFine(double d_m, std::int32_t step_um) {
  const double c = std::floor((d_m * 1e6 - kSafetyUm) / step_um);
  if (!(c > 0)) return 0;  // also NaN
  return c >= 255 ? std::uint8_t{255} : static_cast<std::uint8_t>(c);
}

struct Candidate {
  std::uint32_t i, j, k;
};

// Coarse voxels whose centre lies within band_m + hd of any obstacle that
// asks for a band, in index order (x fastest), each once.
std::vector<Candidate> Candidates(const Site& site, const core::VoxelGridGeometry& g, unsigned threads) {
  const double rho = g.voxel_um * 1e-6;
  const double hd = std::sqrt(3.0) * 0.5 * rho + 1e-6;
  std::vector<std::uint8_t> mark(std::size_t{g.nx} * g.ny * g.nz, 0);
  for (std::size_t o = 0; o < site.obstacles.size(); ++o) {
    const double band = FineBandM(site, o);
    if (band <= 0) continue;
    const Obstacle& ob = *site.obstacles[o];
    const mesh::Aabb box = ob.Bounds();
    const double reach = band + hd;
    auto lo = [&](double v, double origin, std::uint16_t n) {
      const double f = std::floor((v - reach - origin) / rho);
      return static_cast<std::uint32_t>(std::clamp(f, 0.0, static_cast<double>(n)));
    };
    auto hi = [&](double v, double origin, std::uint16_t n) {
      const double f = std::ceil((v + reach - origin) / rho) + 1;
      return static_cast<std::uint32_t>(std::clamp(f, 0.0, static_cast<double>(n)));
    };
    const double ox = g.origin_um.x * 1e-6, oy = g.origin_um.y * 1e-6, oz = g.origin_um.z * 1e-6;
    const std::uint32_t i0 = lo(box.min.x, ox, g.nx), i1 = hi(box.max.x, ox, g.nx);
    const std::uint32_t j0 = lo(box.min.y, oy, g.ny), j1 = hi(box.max.y, oy, g.ny);
    const std::uint32_t k0 = lo(box.min.z, oz, g.nz), k1 = hi(box.max.z, oz, g.nz);
    if (i0 >= i1 || j0 >= j1 || k0 >= k1) continue;
    ParallelFor(k1 - k0, threads, [&](std::size_t dk, unsigned) {
      const std::uint32_t k = k0 + static_cast<std::uint32_t>(dk);
      for (std::uint32_t j = j0; j < j1; ++j) {
        for (std::uint32_t i = i0; i < i1; ++i) {
          const std::size_t idx = (std::size_t{k} * g.ny + j) * g.nx + i;
          if (mark[idx] != 0) continue;
          if (ob.Query(VoxelCentre(g, i, j, k), reach * 2).distance_m <= reach) mark[idx] = 1;
        }
      }
    });
  }
  std::vector<Candidate> out;
  for (std::uint32_t k = 0; k < g.nz; ++k) {
    for (std::uint32_t j = 0; j < g.ny; ++j) {
      for (std::uint32_t i = 0; i < g.nx; ++i) {
        const std::uint8_t m = mark[(std::size_t{k} * g.ny + j) * g.nx + i];
        if (m != 0) out.push_back({i, j, k});
      }
    }
  }
  return out;
}

struct BrickCodes {
  std::vector<std::uint8_t> codes;  // empty for a dropped brick
  double worst_slack_m = 0;
  bool kept = false;
};

// Where fine voxel f of coarse voxel c is centred: the coarse voxel's min
// corner + [f, f + 1) ρ_f, centred at + floor(ρ_f / 2), in µm.
struct FineLattice {
  std::int64_t x0, y0, z0, rf;
  std::uint32_t n;
  Vec3 Centre(std::uint32_t fi, std::uint32_t fj, std::uint32_t fk) const {
    return {static_cast<double>(x0 + fi * rf) * 1e-6, static_cast<double>(y0 + fj * rf) * 1e-6,
            static_cast<double>(z0 + fk * rf) * 1e-6};
  }
  // The middle of the n^3 centres, and a bound on their distance from it.
  Vec3 Middle() const {
    const double half = static_cast<double>((n - 1) * rf) * 0.5;
    return {(static_cast<double>(x0) + half) * 1e-6, (static_cast<double>(y0) + half) * 1e-6,
            (static_cast<double>(z0) + half) * 1e-6};
  }
  double SpanRadiusM() const { return std::sqrt(3.0) * static_cast<double>((n - 1) * rf) * 0.5e-6 + 1e-9; }
};

FineLattice LatticeOf(const core::VoxelGridGeometry& g, const Candidate& c, std::uint32_t n) {
  const std::int64_t rf = g.voxel_um / static_cast<std::int32_t>(n);
  return {g.origin_um.x + std::int64_t{c.i} * g.voxel_um + rf / 2,
          g.origin_um.y + std::int64_t{c.j} * g.voxel_um + rf / 2,
          g.origin_um.z + std::int64_t{c.k} * g.voxel_um + rf / 2, rf, n};
}

// The codes of the brick's n^3 fine voxels, x fastest, and whether it is
// kept: not solid (some code above 0). A code stores m + hd_f, where m is a
// lower bound on the distance from every point of its fine voxel to the
// solids (Site::CubeDistanceBelow over the cube centre ± ceil(ρ_f / 2),
// which holds the voxel), and hd_f the half-diagonal that the core
// subtracts (core::HalfDiagonalUm): min(255, floor((m + hd_f - 1 µm) /
// δ_f)). The core's bound code δ_f - hd_f is then at most m - 1 µm. Where
// the kind knows only its distance at the centre, m = d - √3 ρ_f / 2 and
// the code is the centre's, as in the coarse map. A fine voxel centred
// inside a solid gets code 0.
// Soil is no obstacle: the bucket digs wherever the map lets it, past a dig
// volume's open ends and sides too, so every voxel of the band outside the
// solids gets its brick. Where one had none, a sphere moving into it from a
// voxel with one lost up to ρ√3/2 - ρ_f√3/2 (11 cm at 15 / 2.5 cm) of its
// bound at once, the re-check failed and the slide froze. Solid voxels are
// decided before any exact distance, and the distances are capped just above
// the codes' saturation: neither changes a code, only what they cost.
BrickCodes FineCodes(const Site& site, const core::VoxelGridGeometry& g, const Candidate& c, std::uint32_t n,
                     std::int32_t step_um) {
  const FineLattice f = LatticeOf(g, c, n);
  BrickCodes b;
  // Deep in a solid (the rasteriser's test): every code is 0, dropped.
  if (site.SolidAround(f.Middle(), f.SpanRadiusM())) return b;
  // Codes saturate from (255 δ_f + 1 µm) on; half a µm above that, no
  // value the cap cuts (nor one a few rounding steps below it) changes one.
  const double saturation = 255.0 * step_um * 1e-6;
  const double hd = core::HalfDiagonalUm(static_cast<std::int32_t>(f.rf)) * 1e-6;
  const double half = static_cast<double>((f.rf + 1) / 2) * 1e-6;
  const double cap = (255.0 * step_um + kSafetyUm + 0.5) * 1e-6 - hd;
  b.codes.resize(std::size_t{n} * n * n);
  bool solid = true;
  std::size_t at = 0;
  for (std::uint32_t fk = 0; fk < n; ++fk) {
    for (std::uint32_t fj = 0; fj < n; ++fj) {
      for (std::uint32_t fi = 0; fi < n; ++fi, ++at) {
        // A fine voxel centred inside a solid keeps code 0.
        const double m = site.CubeDistanceBelow(f.Centre(fi, fj, fk), half, cap);
        const double d = m >= 0 ? m + hd : 0;
        const std::uint8_t code = QuantiseFine(d, step_um);
        b.codes[at] = code;
        solid = solid && code == 0;
        b.worst_slack_m = std::max(b.worst_slack_m, std::min(d, saturation) - code * step_um * 1e-6);
      }
    }
  }
  b.kept = !solid;
  if (!b.kept) b.codes = {};
  return b;
}

// Numbers distinct runs of values in the order they first appear; a run
// met again gets the number it had. Along a plane face every voxel at the
// same depth has the same brick and every superblock the same table, and the
// index may name one of either many times (brick_grid.hpp).
template <typename T>
class DistinctRuns {
 public:
  // The run's number, and whether it is new.
  std::pair<std::size_t, bool> Add(const T* run, std::size_t length) {
    std::string key(reinterpret_cast<const char*>(run), length * sizeof(T));
    const auto [at, added] = numbers_.emplace(std::move(key), numbers_.size());
    return {at->second, added};
  }
  std::size_t size() const { return numbers_.size(); }

 private:
  std::unordered_map<std::string, std::size_t> numbers_;
};

// The two-level index of the kept voxels (brick_grid.hpp): voxel v names
// brick number brick_of[v], and superblocks with the same entries share a
// table. The table limit applies to the shared tables.
void BuildIndex(const core::VoxelGridGeometry& g, const std::vector<Candidate>& kept,
                const std::vector<std::uint16_t>& brick_of, BrickData& out) {
  const std::uint32_t e = core::kBrickSuperblockEdge;
  const std::size_t entries = core::kBrickTableEntries;
  const std::uint32_t sx = (g.nx + e - 1) / e, sy = (g.ny + e - 1) / e, sz = (g.nz + e - 1) / e;
  constexpr std::size_t kNone = ~std::size_t{0};
  std::vector<std::size_t> own_table(std::size_t{sx} * sy * sz, kNone);  // per superblock, before sharing
  std::vector<std::uint16_t> own_tables;
  for (std::size_t b = 0; b < kept.size(); ++b) {
    const Candidate& c = kept[b];
    std::size_t& t = own_table[(std::size_t{c.k / e} * sy + c.j / e) * sx + c.i / e];
    if (t == kNone) {
      t = own_tables.size() / entries;
      own_tables.resize(own_tables.size() + entries, core::kNoBrick);
    }
    own_tables[t * entries + ((c.k % e) * e + c.j % e) * e + c.i % e] = brick_of[b];
  }
  DistinctRuns<std::uint16_t> tables;
  std::vector<std::size_t> shared(own_tables.size() / entries);
  out.tables.clear();
  for (std::size_t t = 0; t < shared.size(); ++t) {
    const auto run = own_tables.begin() + static_cast<std::ptrdiff_t>(t * entries);
    const auto [number, added] = tables.Add(&*run, entries);
    shared[t] = number;
    if (added) out.tables.insert(out.tables.end(), run, run + static_cast<std::ptrdiff_t>(entries));
  }
  if (tables.size() > core::kMaxBrickTables) {
    throw ToolError("", "bricks",
                    std::to_string(tables.size()) + " distinct brick tables, more than " +
                        std::to_string(core::kMaxBrickTables) + "; use a narrower fine_band_m or a coarser fine_voxel");
  }
  out.directory.resize(own_table.size());
  for (std::size_t sb = 0; sb < own_table.size(); ++sb) {
    out.directory[sb] = own_table[sb] == kNone ? core::kNoBrick : static_cast<std::uint16_t>(shared[own_table[sb]]);
  }
}

}  // namespace

std::uint32_t FineSubdivision(const Site& site, const core::VoxelGridGeometry& g) {
  if (site.grid.fine_voxel_m <= 0) return 0;
  bool wanted = false;
  for (std::size_t o = 0; o < site.obstacles.size(); ++o) wanted = wanted || FineBandM(site, o) > 0;
  if (!wanted) return 0;
  const auto rf_um = static_cast<std::int64_t>(std::llround(site.grid.fine_voxel_m * 1e6));
  if (rf_um <= 0 || g.voxel_um % rf_um != 0 || g.voxel_um / rf_um < core::kMinBrickSubdivision ||
      g.voxel_um / rf_um > core::kMaxBrickSubdivision || rf_um < core::kMinVoxelUm) {
    throw ToolError(site.path, "grid.fine_voxel",
                    "ρ_f = " + std::to_string(site.grid.fine_voxel_m) +
                        " m must divide ρ = " + std::to_string(g.voxel_um * 1e-6) +
                        " m into 2 to 16 equal parts of at least 1 mm (µm exact), "
                        "or be 0 for no bricks; " +
                        std::to_string(DefaultFineVoxelM(g.voxel_um * 1e-6)) + " m would fit");
  }
  return static_cast<std::uint32_t>(g.voxel_um / rf_um);
}

double FineBandM(const Site& site, std::size_t o) {
  const Obstacle& ob = *site.obstacles[o];
  if (ob.fine_band_m() >= 0) return ob.fine_band_m();
  return ob.IsStencil() ? site.grid.fine_band_m : 0;
}

void GenerateBricks(const Site& site, const std::vector<std::uint8_t>& codes, unsigned threads, SiteMap& out) {
  const core::VoxelGridGeometry& g = out.geometry;
  const std::uint32_t n = FineSubdivision(site, g);
  if (n == 0) return;
  const auto step_um = static_cast<std::int32_t>(std::llround(site.grid.fine_code_step_m * 1e6));
  const std::vector<Candidate> candidates = Candidates(site, g, threads);
  out.fine_candidates = candidates.size();
  std::vector<BrickCodes> bricks(candidates.size());
  ParallelFor(candidates.size(), threads,
              [&](std::size_t c, unsigned) { bricks[c] = FineCodes(site, g, candidates[c], n, step_um); });
  std::vector<Candidate> kept;
  std::vector<std::uint16_t> brick_of;  // per kept voxel
  DistinctRuns<std::uint8_t> stored;    // identical bricks are stored once
  BrickData& b = out.bricks;
  b.subdivision = n;
  b.fine_code_step_um = step_um;
  const std::int32_t hd_um = core::HalfDiagonalUm(g.voxel_um);
  const std::int32_t fine_hd_um = core::HalfDiagonalUm(g.voxel_um / static_cast<std::int32_t>(n));
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (!bricks[c].kept) continue;
    const Candidate& v = candidates[c];
    const std::uint8_t coarse = codes[(std::size_t{v.k} * g.ny + v.j) * g.nx + v.i];
    // The core takes the better of the coarse and the fine bound
    // (VoxelMapView::FinePointUm): a brick that never beats the coarse one
    // changes no value, and only costs bytes and a read.
    const std::uint8_t best = *std::max_element(bricks[c].codes.begin(), bricks[c].codes.end());
    if (std::int64_t{best} * step_um - fine_hd_um <= std::int64_t{coarse} * g.code_step_um - hd_um) continue;
    b.band_max_code = std::max(b.band_max_code, coarse);
    out.fine_worst_slack_m = std::max(out.fine_worst_slack_m, bricks[c].worst_slack_m);
    kept.push_back(v);
    const auto [number, added] = stored.Add(bricks[c].codes.data(), bricks[c].codes.size());
    if (number >= core::kMaxBricks) {
      throw ToolError(site.path, "grid.fine_band",
                      "more than " + std::to_string(core::kMaxBricks) +
                          " distinct fine bricks; use a narrower fine_band / fine_band_m or a coarser fine_voxel");
    }
    brick_of.push_back(static_cast<std::uint16_t>(number));
    if (added) b.codes.insert(b.codes.end(), bricks[c].codes.begin(), bricks[c].codes.end());
  }
  out.brick_voxels = kept.size();
  if (kept.empty()) {
    out.bricks = BrickData{};
    return;
  }
  BuildIndex(g, kept, brick_of, b);
  b.fine_slack_um = static_cast<std::int32_t>(std::ceil(out.fine_worst_slack_m * 1e6));
}

}  // namespace detail
}  // namespace tools::site
