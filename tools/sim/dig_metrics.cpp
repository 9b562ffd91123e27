#include "tools/sim/dig_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/filter/filter.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBisectM = 1e-6;

std::string SiteName(const site::Site& site) { return site.path.empty() ? "site " + site.name : site.path; }

void CheckStep(double step, const char* key) {
  if (!std::isfinite(step) || !(step > 0)) {
    throw ToolError("metrics options", key, "expected a step > 0 m, found " + std::to_string(step));
  }
}

// Distance from p to an axis-aligned box (0 inside): a lower bound on the
// distance to anything inside the box.
double BoxDistance(const mesh::Aabb& b, const Vec3& p) {
  const double dx = std::max({b.min.x - p.x, 0.0, p.x - b.max.x});
  const double dy = std::max({b.min.y - p.y, 0.0, p.y - b.max.y});
  const double dz = std::max({b.min.z - p.z, 0.0, p.z - b.max.z});
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  return d >= 0 ? d : 0;  // NaN bounds (should not happen) prune nothing
}

std::string LinkNameOf(const RunTrace& trace, std::size_t l) {
  if (l < trace.link_names.size() && !trace.link_names[l].empty()) return trace.link_names[l];
  static const char* const kNames[] = {"tracks", "house", "boom", "stick", "bucket"};
  return l < 5 ? kNames[l] : "link " + std::to_string(l);
}

core::LinkMode LinkModeOf(const RunTrace& trace, std::size_t l) {
  if (l < trace.link_modes.size()) return trace.link_modes[l];
  return l == core::kLinkBucket ? core::LinkMode::kSlippery : core::LinkMode::kSticky;
}

nlohmann::json FiniteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

double ColumnMeasureM(const std::function<bool(double)>& inside, double z_lo, double z_hi, double step_m) {
  if (!(z_hi > z_lo) || !std::isfinite(z_lo) || !std::isfinite(z_hi)) return 0;
  CheckStep(step_m, "z_step_m");
  const double count = std::clamp(std::ceil((z_hi - z_lo) / step_m), 1.0, 1e6);
  const auto n = static_cast<std::size_t>(count);
  const double dz = (z_hi - z_lo) / count;
  double total = 0;
  double prev_z = z_lo;
  bool prev = inside(z_lo);
  for (std::size_t i = 1; i <= n; ++i) {
    const double z = i == n ? z_hi : z_lo + static_cast<double>(i) * dz;
    const bool cur = inside(z);
    if (cur == prev) {
      if (cur) total += z - prev_z;
    } else {
      double a = prev_z, b = z;
      for (int it = 0; it < 60 && b - a > kBisectM; ++it) {
        const double m = 0.5 * (a + b);
        (inside(m) == prev ? a : b) = m;
      }
      const double t = 0.5 * (a + b);
      total += prev ? t - prev_z : z - t;
    }
    prev_z = z;
    prev = cur;
  }
  return total;
}

std::optional<double> StencilPenetrationM(const site::Site& site, const Vec3& p) {
  std::vector<const site::Obstacle*> stencils;
  for (const auto& o : site.obstacles) {
    if (o && o->IsStencil()) stencils.push_back(o.get());
  }
  if (stencils.empty()) return std::nullopt;
  const auto inside = [&](const Vec3& q) {
    for (const site::Obstacle* s : stencils) {
      if (s->Inside(q)) return true;
    }
    return false;
  };
  if (!inside(p)) {
    double d = kInf;
    for (const site::Obstacle* s : stencils) d = std::min(d, s->Distance(p));
    return -d;
  }
  // Inside: the shortest way out along 26 directions, by doubling then bisection.
  double best = kInf;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const Vec3 dir = Normalized(Vec3{double(dx), double(dy), double(dz)});
        double lo = 0, hi = 1e-3;
        while (hi < 1e3 && hi < best && inside(p + dir * hi)) {
          lo = hi;
          hi *= 2;
        }
        if (hi >= best || inside(p + dir * hi)) continue;
        for (int it = 0; it < 60 && hi - lo > kBisectM; ++it) {
          const double m = 0.5 * (lo + hi);
          (inside(p + dir * m) ? lo : hi) = m;
        }
        best = std::min(best, hi);
      }
    }
  }
  return std::isfinite(best) ? best : 1e3;
}

namespace {

// Soil removed from every column: where it went below the stencils'
// surface (beyond), and how much of it lay in their dig volumes.
void AddRemovedColumns(const SoilModel& soil, const site::Site& site, const MetricsOptions& options, SoilVolumes& v) {
  const SoilGrid& g = soil.Grid();
  const double area = g.CellAreaM2();
  for (std::size_t iy = 0; iy < g.ny; ++iy) {
    const double y = g.CentreY(iy);
    for (std::size_t ix = 0; ix < g.nx; ++ix) {
      const double x = g.CentreX(ix);
      const double h0 = soil.InitialZ(ix, iy), h1 = soil.Z(ix, iy);
      if (h0 - h1 <= 0) continue;
      const auto in_stencil = [&](double z) { return site.InsideStencilSolid({x, y, z}); };
      const auto in_dig_volume = [&](double z) { return site.InDigVolume({x, y, z}); };
      const double beyond = ColumnMeasureM(in_stencil, h1, h0, options.z_step_m);
      if (beyond > 0) {
        v.beyond_m3 += beyond * area;
        v.beyond_max_depth_m = std::max(v.beyond_max_depth_m, beyond);
        ++v.beyond_cells;
      }
      v.target_removed_m3 += area * ColumnMeasureM(in_dig_volume, h1, h0, options.z_step_m);
    }
  }
}

// The stencils' whole dig volume: every cell over their dig boxes, from
// their floor up to the initial ground.
double TargetVolumeM3(const SoilModel& soil, const site::Site& site, const MetricsOptions& options) {
  const SoilGrid& g = soil.Grid();
  const mesh::Aabb box = site.DigBounds();
  const double z_floor = box.min.z;
  if (!std::isfinite(z_floor) || box.min.x > box.max.x || box.min.y > box.max.y) return 0;
  double target_m3 = 0;
  for (std::size_t iy = 0; iy < g.ny; ++iy) {
    const double y = g.CentreY(iy);
    if (y < box.min.y || y > box.max.y) continue;
    for (std::size_t ix = 0; ix < g.nx; ++ix) {
      const double x = g.CentreX(ix);
      if (x < box.min.x || x > box.max.x) continue;
      const auto in_dig_volume = [&](double z) { return site.InDigVolume({x, y, z}); };
      target_m3 +=
          g.CellAreaM2() * ColumnMeasureM(in_dig_volume, z_floor, soil.InitialZ(ix, iy), options.target_z_step_m);
    }
  }
  return target_m3;
}

}  // namespace

SoilVolumes ComputeSoilVolumes(const SoilModel& soil, const site::Site& site, const MetricsOptions& options) {
  CheckStep(options.z_step_m, "z_step_m");
  CheckStep(options.target_z_step_m, "target_z_step_m");
  if (!std::isfinite(options.beyond_tolerance_depth_m) || options.beyond_tolerance_depth_m < 0) {
    throw ToolError("metrics options", "beyond_tolerance_depth_m", "expected a finite depth >= 0");
  }
  SoilVolumes v;
  v.cell_m = soil.Grid().cell_m;
  v.removed_m3 = soil.RemovedVolumeM3();
  v.cut_area_m2 = soil.CutAreaM2();
  v.max_cut_depth_m = soil.MaxCutDepthM();
  v.beyond_tolerance_m3 = options.beyond_tolerance_depth_m * v.cut_area_m2;
  for (const auto& o : site.obstacles) v.has_stencil = v.has_stencil || (o && o->IsStencil());
  if (v.has_stencil) {
    AddRemovedColumns(soil, site, options, v);
    v.target_m3 = TargetVolumeM3(soil, site, options);
  }
  v.target_fraction = v.target_m3 > 0 ? std::min(1.0, v.target_removed_m3 / v.target_m3) : 0;
  return v;
}

namespace {

// Telemetry, one pass over every cycle: the controller's own clearance
// minima, outcomes, work and the teeth's deepest stencil penetration.
void ScanTelemetry(const RunTrace& trace, const site::Site& site, const MetricsOptions& options, RunMetrics& m) {
  const std::size_t n = trace.samples.size();
  const std::size_t links = m.links.size();
  const std::size_t pen_every = std::max<std::size_t>(1, options.penetration_every_cycles);
  std::uint64_t reads = 0;
  double best_pen = -kInf;
  for (std::size_t i = 0; i < n; ++i) {
    const core::TelemetryRecord& t = trace.samples[i].telemetry;
    for (std::size_t l = 0; l < links && l < core::kMaxLinks; ++l) {
      const double c = UmToM(t.link_clearance_um[l]);
      if (c < m.links[l].telemetry_min_m) {
        m.links[l].telemetry_min_m = c;
        m.links[l].telemetry_min_sample = i;
      }
    }
    if (core::IsSlide(t.outcome) || t.contact_spheres > 0) ++m.slippery_contact_cycles;
    ++m.outcome_cycles[core::FilterOutcomeName(t.outcome)];
    ++m.status_cycles[core::CycleStatusName(t.status)];
    m.max_voxel_reads = std::max(m.max_voxel_reads, t.voxel_reads);
    reads += t.voxel_reads;
    if (i % pen_every == 0 || i + 1 == n) {
      const std::optional<double> p = StencilPenetrationM(site, trace.samples[i].teeth_m);
      if (p && *p > best_pen) {
        best_pen = *p;
        m.max_teeth_penetration_m = p;
        m.max_teeth_penetration_sample = i;
      }
    }
  }
  m.slippery_contact_s = static_cast<double>(m.slippery_contact_cycles) * trace.period_s;
  m.mean_voxel_reads = static_cast<double>(reads) / static_cast<double>(n);
}

// Exact clearances, sphere against obstacle geometry, on a subset of
// samples: every `clearance_every_cycles`-th, the last, and each link's
// telemetry minimum.
void CheckExactClearances(const RunTrace& trace, const site::Site& site, const MetricsOptions& options, RunMetrics& m) {
  const std::size_t n = trace.samples.size();
  const std::size_t every = std::max<std::size_t>(1, options.clearance_every_cycles);
  std::vector<bool> check(n, false);
  for (std::size_t i = 0; i < n; i += every) check[i] = true;
  check[n - 1] = true;
  for (const LinkClearance& lc : m.links) check[lc.telemetry_min_sample] = true;
  // Utilities too: the map leaves them out, the controller checks them exactly.
  const std::vector<const site::Obstacle*> obstacles = site.AllObstacles();
  std::vector<mesh::Aabb> bounds;
  for (const site::Obstacle* o : obstacles) {
    if (!o) throw ToolError(SiteName(site), "obstacles", "null obstacle");
    bounds.push_back(o->Bounds());
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!check[i]) continue;
    ++m.clearance_samples_checked;
    const auto spheres = PoseSpheres(trace, trace.samples[i].actual);
    for (std::size_t l = 0; l < m.links.size(); ++l) {
      LinkClearance& lc = m.links[l];
      for (const WorldSphere& s : spheres[l]) {
        for (std::size_t o = 0; o < obstacles.size(); ++o) {
          // Skip obstacles whose box is already farther than this link's minimum.
          if (BoxDistance(bounds[o], s.centre_m) - s.radius_m >= lc.true_min_m) continue;
          // Capped: the query may stop once it cannot beat this link's minimum.
          const double cap = lc.true_min_m + s.radius_m;
          const double c = obstacles[o]->Query(s.centre_m, cap).distance_m - s.radius_m;
          if (c < lc.true_min_m) {
            lc.true_min_m = c;
            lc.true_min_sample = i;
          }
        }
      }
    }
  }
}

}  // namespace

RunMetrics ComputeRunMetrics(const RunTrace& trace, const site::Site& site, const MetricsOptions& options) {
  ValidateTrace(trace);
  const std::size_t links = trace.link_spheres.size();
  RunMetrics m;
  m.cycles = trace.samples.size();
  m.period_s = trace.period_s;
  m.duration_s = static_cast<double>(m.cycles) * trace.period_s;
  m.k_m = trace.k_m;
  m.links.resize(links);
  for (std::size_t l = 0; l < links; ++l) {
    m.links[l].name = LinkNameOf(trace, l);
    m.links[l].mode = LinkModeOf(trace, l);
    m.links[l].has_spheres = !trace.link_spheres[l].empty();
    m.links[l].telemetry_min_m = kInf;
    m.links[l].true_min_m = kInf;
  }
  ScanTelemetry(trace, site, options, m);
  CheckExactClearances(trace, site, options, m);
  m.sticky_min_telemetry_m = kInf;
  m.sticky_min_true_m = kInf;
  for (const LinkClearance& lc : m.links) {
    if (lc.mode != core::LinkMode::kSticky || !lc.has_spheres) continue;
    m.sticky_min_telemetry_m = std::min(m.sticky_min_telemetry_m, lc.telemetry_min_m);
    m.sticky_min_true_m = std::min(m.sticky_min_true_m, lc.true_min_m);
  }
  return m;
}

DigMetrics ComputeDigMetrics(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                             const MetricsOptions& options) {
  DigMetrics d;
  d.scenario_name = trace.scenario_name;
  d.run = ComputeRunMetrics(trace, site, options);
  d.soil = ComputeSoilVolumes(soil, site, options);
  return d;
}

std::string FormatDigSummary(const DigMetrics& d) {
  std::string s;
  char buf[256];
  const auto line = [&](const char* fmt, auto... args) {
    if constexpr (sizeof...(args) == 0) {
      s += fmt;  // plain text: clang's -Wformat-security refuses a non-literal format without arguments
    } else {
      std::snprintf(buf, sizeof buf, fmt, args...);
      s += buf;
    }
    s += '\n';
  };
  const SoilVolumes& v = d.soil;
  const RunMetrics& r = d.run;
  line("soil: removed %.3f m3 over %.2f m2 (deepest cut %.3f m, cell %.3f m)", v.removed_m3, v.cut_area_m2,
       v.max_cut_depth_m, v.cell_m);
  if (v.has_stencil) {
    line("dug beyond the stencil: %.4f m3 (tolerance %.4f m3, deepest %.3f m) %s", v.beyond_m3, v.beyond_tolerance_m3,
         v.beyond_max_depth_m, d.BeyondWithinTolerance() ? "OK" : "FAIL");
    line("target removed: %.3f of %.3f m3 (%.1f %%)", v.target_removed_m3, v.target_m3, 100.0 * v.target_fraction);
  } else {
    line("no stencil in the site: no volume beyond or target");
  }
  if (r.max_teeth_penetration_m) {
    line("teeth: max signed distance into the stencil %.3f m (cycle %zu; <= 0 is outside)", *r.max_teeth_penetration_m,
         r.max_teeth_penetration_sample);
  }
  line("slippery contact: %.2f s (%zu of %zu cycles)", r.slippery_contact_s, r.slippery_contact_cycles, r.cycles);
  line("minimum clearance per link (controller estimate / exact), k = %.3f m:", r.k_m);
  for (const LinkClearance& lc : r.links) {
    if (!lc.has_spheres) continue;
    line("  %-8s %-8s %8.3f / %8.3f m%s", lc.name.c_str(), lc.mode == core::LinkMode::kSticky ? "sticky" : "slippery",
         lc.telemetry_min_m, lc.true_min_m,
         lc.mode == core::LinkMode::kSticky && lc.true_min_m < r.k_m ? "  BELOW k" : "");
  }
  std::string outcomes = "outcomes:";
  for (const auto& [name, count] : r.outcome_cycles) outcomes += " " + name + " " + std::to_string(count);
  s += outcomes + "\n";
  line("filter work: max %u voxel reads per cycle, mean %.1f", r.max_voxel_reads, r.mean_voxel_reads);
  return s;
}

nlohmann::json DigMetricsToJson(const DigMetrics& d) {
  using nlohmann::json;
  const SoilVolumes& v = d.soil;
  const RunMetrics& r = d.run;
  json links = json::array();
  for (const LinkClearance& lc : r.links) {
    links.push_back({{"name", lc.name},
                     {"mode", lc.mode == core::LinkMode::kSticky ? "sticky" : "slippery"},
                     {"has_spheres", lc.has_spheres},
                     {"telemetry_min_clearance_m", FiniteOrNull(lc.telemetry_min_m)},
                     {"telemetry_min_cycle", lc.telemetry_min_sample},
                     {"true_min_clearance_m", FiniteOrNull(lc.true_min_m)},
                     {"true_min_cycle", lc.true_min_sample}});
  }
  json out = {
      {"scenario", d.scenario_name},
      {"soil",
       {{"cell_m", v.cell_m},
        {"removed_m3", v.removed_m3},
        {"cut_area_m2", v.cut_area_m2},
        {"max_cut_depth_m", v.max_cut_depth_m},
        {"has_stencil", v.has_stencil},
        {"beyond_m3", v.beyond_m3},
        {"beyond_tolerance_m3", v.beyond_tolerance_m3},
        {"beyond_within_tolerance", d.BeyondWithinTolerance()},
        {"beyond_max_depth_m", v.beyond_max_depth_m},
        {"beyond_cells", v.beyond_cells},
        {"target_m3", v.target_m3},
        {"target_removed_m3", v.target_removed_m3},
        {"target_fraction", v.target_fraction}}},
      {"run",
       {{"cycles", r.cycles},
        {"period_s", r.period_s},
        {"duration_s", r.duration_s},
        {"k_m", r.k_m},
        {"links", links},
        {"clearance_samples_checked", r.clearance_samples_checked},
        {"sticky_min_telemetry_clearance_m", FiniteOrNull(r.sticky_min_telemetry_m)},
        {"sticky_min_true_clearance_m", FiniteOrNull(r.sticky_min_true_m)},
        {"sticky_clear_of_k", d.StickyClearOfK()},
        {"slippery_contact_cycles", r.slippery_contact_cycles},
        {"slippery_contact_s", r.slippery_contact_s},
        {"outcome_cycles", r.outcome_cycles},
        {"status_cycles", r.status_cycles},
        {"max_voxel_reads", r.max_voxel_reads},
        {"mean_voxel_reads", r.mean_voxel_reads},
        {"max_teeth_penetration_m",
         r.max_teeth_penetration_m ? FiniteOrNull(*r.max_teeth_penetration_m) : json(nullptr)},
        {"max_teeth_penetration_cycle", r.max_teeth_penetration_sample}}},
  };
  return out;
}

void WriteDigMetricsJson(const std::string& path, const DigMetrics& metrics) {
  WriteFileAtomically(path, DigMetricsToJson(metrics).dump(2) + "\n");
}

}  // namespace tools::sim
