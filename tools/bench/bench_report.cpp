#include "tools/bench/bench_report.hpp"

#include <cstdio>
#include <sstream>

#include "core/cycle/controller.hpp"

namespace tools::bench {

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string Time(double s) {
  if (s <= 0) return "n/a";
  if (s < 1e-6) return Fmt("%.1f ns", s * 1e9);
  if (s < 1e-3) return Fmt("%.2f µs", s * 1e6);
  if (s < 1) return Fmt("%.2f ms", s * 1e3);
  return Fmt("%.2f s", s);
}

std::string Ratio(double peer_s, double ours_s) {
  if (peer_s <= 0 || ours_s <= 0) return "n/a";
  const double r = peer_s / ours_s;
  return r >= 100 ? Fmt("%.0f×", r) : Fmt("%.1f×", r);
}

namespace {

std::string CaseLine(const CycleCase& c) {
  const core::TelemetryRecord& t = c.output.telemetry;
  std::ostringstream s;
  s << c.name << ": " << DescribeJoints(c.input.measured) << "; command reach " << c.input.command.reach << " swing "
    << c.input.command.swing << " lift " << c.input.command.lift << "; k " << c.config.k_um / 1000 << " mm -> outcome "
    << core::FilterOutcomeName(t.outcome) << ", bucket spheres in contact " << t.contact_spheres << ", voxel reads "
    << t.voxel_reads << ", whole-model checks " << c.checks;
  return s.str();
}

std::string SceneSummary(const World& w) {
  const core::TablesView& t = w.scene.tables;
  const core::VoxelGridGeometry& g = t.map.geometry();
  std::ostringstream s;
  s << "- scene: " << w.scene.name << " (" << w.scene.description << ")\n";
  s << "- map: " << g.nx << " × " << g.ny << " × " << g.nz << " = " << w.scene.voxel_count() << " voxels at ρ "
    << g.voxel_um / 1000.0 << " mm, δ " << g.code_step_um / 1000.0 << " mm\n";
  s << "- model: " << w.scene.sphere_count() << " spheres (";
  for (std::uint32_t l = 0; l < t.model.link_count; ++l) {
    s << (l ? ", " : "") << t.link_names[l] << " " << t.model.links[l].sphere_count;
  }
  s << "), k " << w.scene.k_m << " m\n";
  s << "- FCL peer, three representations of the same obstacles: (P) " << w.peer->solid_count()
    << " solids, boxes and cylinders as FCL primitives where the site has them (" << w.peer->triangle_count()
    << " mesh triangles otherwise); (M) " << w.mesh_peer->solid_count() << " BVH meshes (OBBRSS), "
    << w.mesh_peer->triangle_count() << " triangles from Obstacle::Triangulate(); (F) the same meshes refined to "
    << w.fine_peer->triangle_count() << " triangles of edge <= ρ, like a surveyed or CAD model of the site. "
    << w.scene.sphere_count()
    << " sphere objects; the boolean check: two DynamicAABBTree managers, spheres inflated by k\n";
  s << "- worst-case bound on voxel reads per cycle (MaxVoxelReadsPerCycle): " << core::MaxVoxelReadsPerCycle(t.model)
    << "\n";
  return s.str();
}

// The main table: our times against each FCL representation's, and the
// worst case's latency spread.
std::string SideBySideSection(const World& w, const BenchTimes& t, std::size_t spread_samples, const Spread& spread) {
  std::ostringstream mt;
  const std::uint32_t n = w.scene.sphere_count();
  auto row = [&](const std::string& what, double ours, double p, double m, double f) {
    mt << "| " << what << " | " << Time(ours) << " | " << Time(p) << " | " << Ratio(p, ours) << " | " << Time(m)
       << " | " << Ratio(m, ours) << " | " << Time(f) << " | " << Ratio(f, ours) << " |\n";
  };
  mt << "\n## Side by side (one run, mean CPU time per call)\n\n"
     << "| what | ours | FCL (P) | (P) / ours | FCL (M) | (M) / ours | FCL (F) | (F) / ours |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  row("clearance of all " + std::to_string(n) + " spheres vs per-sphere `fcl::distance` (worst-case joints)",
      t.clearance, t.fp.distance, t.fm.distance, t.ff.distance);
  row("**full cycle, worst-case slippery** vs one inflated broadphase check (same joints)", t.worst, t.fp.check,
      t.fm.check, t.ff.check);
  row("**full cycle, worst-case slippery** vs per-sphere distances (same joints)", t.worst, t.fp.distance,
      t.fm.distance, t.ff.distance);
  row("full cycle, nominal vs one inflated broadphase check (nominal joints)", t.nominal, t.fp.check_nominal,
      t.fm.check_nominal, t.ff.check_nominal);
  row("full cycle, sticky stop vs one inflated broadphase check (worst-case joints)", t.sticky, t.fp.check, t.fm.check,
      t.ff.check);
  mt << "| forward kinematics: 5 link frames and all " << n << " sphere centres | " << Time(t.fk) << " | | | | | | |\n"
     << "\nFCL's check includes moving its " << n << " sphere objects and updating the broadphase tree, as one "
     << "check per cycle must; ours includes forward and inverse kinematics. Worst-case cycle over " << spread_samples
     << " separately timed steps (wall clock): median " << Time(spread.p50_s) << ", p99 " << Time(spread.p99_s)
     << ", max " << Time(spread.max_s) << ".\n";
  return mt.str();
}

std::string TableGenerationSection(const World& w) {
  std::ostringstream mt;
  const MapTiming& mtm = w.scene.map_timing;
  mt << "\n## Table generation\n\n";
  if (mtm.measured) {
    mt << "- " << mtm.method << ", " << w.scene.voxel_count() << " voxels: total " << Time(mtm.total_s);
    if (mtm.edt_s > 0) {
      mt << "; EDT alone " << Time(mtm.edt_s) << "; rasterisation " << Time(mtm.raster_s) << "; refinement "
         << Time(mtm.refine_s) << " (" << mtm.refined_voxels << " voxels); worst slack measured "
         << Fmt("%.4f", mtm.worst_slack_m) << " m";
    }
    mt << "\n";
  }
  return mt.str();
}

std::string TimeTargetsSection(const BenchTimes& t) {
  const double worst = t.worst;
  const PeerTimes& fp = t.fp;
  const PeerTimes& fm = t.fm;
  const PeerTimes& ff = t.ff;
  auto verdict = [](double peer_s, double ours_s, double target) {
    return peer_s > 0 && ours_s > 0 && peer_s / ours_s >= target ? "yes" : "no";
  };
  std::ostringstream mt;
  mt << "\n## Time targets\n\n"
     << "| target | FCL (P) | met | FCL (M) | met | FCL (F) | met |\n|---|---|---|---|---|---|---|\n"
     << "| worst-case cycle ≥ 300× faster than FCL's boolean check | " << Ratio(fp.check, worst) << " | "
     << verdict(fp.check, worst, 300) << " | " << Ratio(fm.check, worst) << " | " << verdict(fm.check, worst, 300)
     << " | " << Ratio(ff.check, worst) << " | " << verdict(ff.check, worst, 300) << " |\n"
     << "| worst-case cycle ≥ 10,000× faster than FCL's distances | " << Ratio(fp.distance, worst) << " | "
     << verdict(fp.distance, worst, 10000) << " | " << Ratio(fm.distance, worst) << " | "
     << verdict(fm.distance, worst, 10000) << " | " << Ratio(ff.distance, worst) << " | "
     << verdict(ff.distance, worst, 10000) << " |\n";
  return mt.str();
}

}  // namespace

std::string SceneAndCyclesSection(const World& w, const SetupTimes& setup) {
  std::ostringstream md;
  md << "## Scene\n\n"
     << SceneSummary(w) << "- setup, wall clock: scene " << Time(setup.scene_s) << ", finding the cycles "
     << Time(setup.cases_s) << ", FCL objects " << Time(setup.fcl_s) << "\n\n";
  md << "## Cycles\n\n";
  for (const CycleCase* c : {&w.cases.nominal, &w.cases.sticky, &w.cases.worst}) {
    md << "- " << CaseLine(*c) << "\n  (" << c->note << ")\n";
  }
  return md.str();
}

std::string TimingSections(const World& w, const BenchTimes& times, std::size_t spread_samples, const Spread& spread) {
  return SideBySideSection(w, times, spread_samples, spread) + TableGenerationSection(w) + TimeTargetsSection(times);
}

}  // namespace tools::bench
