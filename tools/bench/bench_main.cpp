// stickslip-bench: the method's cost against FCL's, side by side, on one
// scene (docs/performance.md). Google Benchmark times each piece; one run prints our
// time, FCL's and the ratio, and checks that every sphere's clearance is at
// most FCL's exact distance (a second, independent conservativeness check).
//
//   stickslip-bench [--site FILE (--machine FILE | --synthetic-machine)] [--voxel M] [--synthetic]
//                   [--smoke] [--report FILE.md] [--write-image FILE.img]
//                   [--benchmark_... flags]
//
// --smoke runs every benchmark once (CTest), asserts conservativeness and
// the constructed cases, and asserts no timing. Exit 1 on a failed check,
// 2 on bad input.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/clearance/clearance.hpp"
#include "core/cycle/controller.hpp"
#include "core/kinematics/excavator_kinematics.hpp"
#include "tools/bench/cases.hpp"
#include "tools/bench/fast_path_check.hpp"
#include "tools/bench/fcl_peer.hpp"
#include "tools/bench/scene.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace {

using tools::bench::Cases;
using tools::bench::CycleCase;
using tools::bench::FclPeer;
using tools::bench::Scene;
using tools::bench::WorldSphere;

struct Options {
  std::string site, machine, report, write_image;
  double voxel_m = 0;
  bool synthetic = false;
  bool synthetic_machine = false;
  bool smoke = false;
  bool help = false;
};

// Our options are taken out; everything else goes to Google Benchmark.
Options ParseOptions(int& argc, char** argv) {
  Options o;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const std::string& name) -> std::string {
      if (i + 1 >= argc) throw tools::ToolError("command line", name, "expected a value after " + name);
      return argv[++i];
    };
    if (a == "--site") {
      o.site = value(a);
    } else if (a == "--machine") {
      o.machine = value(a);
    } else if (a == "--report") {
      o.report = value(a);
    } else if (a == "--write-image") {
      o.write_image = value(a);
    } else if (a == "--voxel") {
      const std::string v = value(a);
      std::size_t used = 0;
      try {
        o.voxel_m = std::stod(v, &used);
      } catch (...) {
        used = 0;
      }
      if (used != v.size() || !(o.voxel_m > 0.01 && o.voxel_m <= 5)) {
        throw tools::ToolError("command line", a, "expected a voxel edge in (0.01, 5] m, found \"" + v + "\"");
      }
    } else if (a == "--synthetic") {
      o.synthetic = true;
    } else if (a == "--synthetic-machine") {
      o.synthetic_machine = true;
    } else if (a == "--smoke") {
      o.smoke = true;
    } else if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a.rfind("--benchmark_", 0) == 0) {
      rest.push_back(argv[i]);
    } else {
      throw tools::ToolError("command line", a, "unknown option (see --help)");
    }
  }
  if (!o.site.empty() && o.machine.empty() == !o.synthetic_machine) {
    throw tools::ToolError("command line", "--site",
                           "--site takes exactly one of --machine FILE and --synthetic-machine");
  }
  if (o.site.empty() && (!o.machine.empty() || o.synthetic_machine)) {
    throw tools::ToolError("command line", "--machine", "a machine needs a --site");
  }
  for (std::size_t i = 0; i < rest.size(); ++i) argv[i] = rest[i];
  argc = static_cast<int>(rest.size());
  return o;
}

// Mean CPU time per iteration of every finished benchmark, by name. CPU
// time, not wall time: on a shared machine preemption inflates wall time for
// ours and FCL's alike, and one call never blocks.
class CapturingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration && !r.error_occurred && r.iterations > 0) {
        seconds_[r.benchmark_name()] = r.cpu_accumulated_time / static_cast<double>(r.iterations);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  double Seconds(const std::string& name) const {
    const auto it = seconds_.find(name);
    return it == seconds_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> seconds_;
};

// Everything a benchmark body needs, built once before any runs.
struct World {
  Scene scene;
  Cases cases;
  std::unique_ptr<FclPeer> peer;             // primitives where the site has them
  std::unique_ptr<FclPeer> mesh_peer;        // every obstacle as a BVH mesh
  std::unique_ptr<FclPeer> fine_peer;        // the meshes refined to ρ-sized triangles
  std::vector<WorldSphere> worst_spheres;    // at the worst case's measured joints
  std::vector<WorldSphere> nominal_spheres;  // at the nominal case's
};

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// Human units for a time in seconds.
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

std::string CaseLine(const CycleCase& c) {
  const core::TelemetryRecord& t = c.output.telemetry;
  std::ostringstream s;
  s << c.name << ": " << tools::bench::DescribeJoints(c.input.measured) << "; command reach " << c.input.command.reach
    << " swing " << c.input.command.swing << " lift " << c.input.command.lift << "; k " << c.config.k_um / 1000
    << " mm -> outcome " << core::FilterOutcomeName(t.outcome) << ", bucket spheres in contact " << t.contact_spheres
    << ", voxel reads " << t.voxel_reads << ", whole-model checks " << c.checks;
  return s.str();
}

// Our clearance <= FCL's exact distance, for every sphere at every given
// configuration. Also: FCL's inflated check says "collision" only where
// ours says "below k".
struct ConservativenessResult {
  std::size_t configurations = 0;
  std::size_t spheres_checked = 0;
  std::size_t violations = 0;
  std::size_t boolean_disagreements = 0;
  double smallest_margin_m = 1e30;  // min over spheres of (FCL - ours)
  double largest_gap_m = 0;         // max of (FCL - ours) over unsaturated, in-map spheres
  std::string largest_gap_where;
  std::string first_violation;
};

ConservativenessResult CheckConservative(const World& w, FclPeer& peer,
                                         const std::vector<core::JointAngles>& configurations) {
  ConservativenessResult r;
  const core::TablesView& t = w.scene.tables;
  const std::uint32_t n = w.scene.sphere_count();
  const double saturated_m = core::kCodeMax * t.map.geometry().code_step_um * 1e-6;
  std::vector<std::int32_t> ours(n);
  std::vector<double> fcl;
  for (std::size_t c = 0; c < configurations.size(); ++c) {
    const core::ExcavatorPoses fk = core::ForwardKinematics(t.kinematics, configurations[c]);
    core::WorkCounter work;
    core::EvaluateSphereClearances(t.map, t.model, fk.link, ours.data(), n, work);
    const std::vector<WorldSphere> spheres = tools::bench::PlaceSpheres(t, configurations[c]);
    peer.Place(spheres);
    peer.Distances(fcl);
    std::int32_t f_r = std::numeric_limits<std::int32_t>::max();
    for (std::uint32_t s = 0; s < n; ++s) {
      const double our_m = ours[s] * 1e-6;
      const double gap = fcl[s] - our_m;
      f_r = std::min(f_r, ours[s]);
      ++r.spheres_checked;
      // 1 µm: our value is an integer count of µm, FCL's a double.
      if (our_m > fcl[s] + 1e-6) {
        if (r.violations++ == 0) {
          r.first_violation = "configuration " + std::to_string(c) + " sphere " + std::to_string(s) + ": ours " +
                              Fmt("%.6f", our_m) + " m > FCL " + Fmt("%.6f", fcl[s]) + " m";
        }
      }
      r.smallest_margin_m = std::min(r.smallest_margin_m, gap);
      // The gap means something only where the error budget applies: FCL
      // sees no contact (by a millimetre: FCL's mesh distance for a sphere
      // touching the surface can come out a hair above 0), and the code is
      // neither 0 (inside) nor saturated.
      const double code_m = our_m + t.map.half_diagonal_um() * 1e-6 + spheres[s].radius_m;
      const bool meaningful =
          ours[s] != core::kOutsideMapClearanceUm && fcl[s] > 1e-3 && code_m > 1e-9 && code_m < saturated_m - 1e-9;
      if (meaningful && gap > r.largest_gap_m) {
        r.largest_gap_m = gap;
        r.largest_gap_where = "configuration " + std::to_string(c) + ", link " + std::to_string(spheres[s].link) +
                              ", sphere " + std::to_string(s) + " (ours " + Fmt("%.3f", our_m) + " m, FCL " +
                              Fmt("%.3f", fcl[s]) + " m)";
      }
    }
    const bool fcl_collides = peer.InflatedCollides();
    const bool ours_below_k = f_r < static_cast<std::int32_t>(std::lround(w.scene.k_m * 1e6));
    if (fcl_collides && !ours_below_k) ++r.boolean_disagreements;
    ++r.configurations;
  }
  return r;
}

void RegisterBenchmarks(World& w, bool smoke) {
  auto once = [smoke](benchmark::internal::Benchmark* b) {
    b->Unit(benchmark::kMicrosecond);
    if (smoke) b->Iterations(1);
  };
  const core::TablesView& t = w.scene.tables;

  once(benchmark::RegisterBenchmark("ours/forward_kinematics_all_spheres", [&w](benchmark::State& st) {
    const core::TablesView& tv = w.scene.tables;
    std::vector<core::Vec3Um> centres(w.scene.sphere_count());
    const core::JointAngles q = w.cases.worst.input.measured;
    for (auto _ : st) {
      const core::ExcavatorPoses fk = core::ForwardKinematics(tv.kinematics, q);
      std::size_t n = 0;
      for (std::uint32_t l = 0; l < tv.model.link_count; ++l) {
        for (std::uint32_t s = 0; s < tv.model.links[l].sphere_count; ++s) {
          centres[n++] = core::Apply(fk.link[l], tv.model.links[l].spheres[s].centre_um);
        }
      }
      benchmark::DoNotOptimize(centres.data());
      benchmark::ClobberMemory();
    }
  }));

  once(benchmark::RegisterBenchmark("ours/clearance_whole_model", [&w](benchmark::State& st) {
    const core::TablesView& tv = w.scene.tables;
    const core::ExcavatorPoses fk = core::ForwardKinematics(tv.kinematics, w.cases.worst.input.measured);
    for (auto _ : st) {
      core::ClearanceReport r{};
      core::WorkCounter work;
      core::EvaluateClearance(tv.map, tv.model, fk.link, r, work);
      benchmark::DoNotOptimize(r);
    }
  }));

  for (const CycleCase* c : {&w.cases.nominal, &w.cases.sticky, &w.cases.worst}) {
    const std::string name = c->name == "nominal"       ? "ours/cycle_nominal"
                             : c->name == "sticky stop" ? "ours/cycle_sticky_stop"
                                                        : "ours/cycle_worst_case_slippery";
    once(benchmark::RegisterBenchmark(name.c_str(), [&w, c](benchmark::State& st) {
      core::ControllerState state{};
      if (core::InitController(w.scene.tables, c->config, state) != core::Status::kOk) {
        st.SkipWithError("InitController failed");
        return;
      }
      core::CycleOutput out{};
      for (auto _ : st) {
        state.have_setpoint = false;  // every iteration the same step as the first
        core::Step(w.scene.tables, c->config, state, c->input, out);
        benchmark::DoNotOptimize(out);
      }
      if (out.telemetry.outcome != c->output.telemetry.outcome) st.SkipWithError("the step changed its outcome");
    }));
  }

  for (const auto& [prefix, peer] : {std::pair<std::string, FclPeer*>{"fcl", w.peer.get()},
                                     std::pair<std::string, FclPeer*>{"fcl_mesh", w.mesh_peer.get()},
                                     std::pair<std::string, FclPeer*>{"fcl_fine", w.fine_peer.get()}}) {
    FclPeer* p = peer;
    once(benchmark::RegisterBenchmark((prefix + "/distance_per_sphere").c_str(), [&w, p](benchmark::State& st) {
      p->Place(w.worst_spheres);
      std::vector<double> d;
      for (auto _ : st) {
        p->Distances(d);
        benchmark::DoNotOptimize(d.data());
      }
    }));
    once(benchmark::RegisterBenchmark((prefix + "/inflated_broadphase_check").c_str(), [&w, p](benchmark::State& st) {
      for (auto _ : st) benchmark::DoNotOptimize(p->PlaceAndCheck(w.worst_spheres));
    }));
    once(benchmark::RegisterBenchmark((prefix + "/inflated_broadphase_check_nominal").c_str(),
                                      [&w, p](benchmark::State& st) {
                                        for (auto _ : st) benchmark::DoNotOptimize(p->PlaceAndCheck(w.nominal_spheres));
                                      }));
  }
  (void)t;
}

// Per-cycle latency spread of a case over many single, separately timed steps.
struct Spread {
  double p50_s = 0, p99_s = 0, max_s = 0;
};

Spread MeasureSpread(const World& w, const CycleCase& c, std::size_t samples) {
  core::ControllerState state{};
  (void)core::InitController(w.scene.tables, c.config, state);
  std::vector<double> s(samples);
  core::CycleOutput out{};
  for (std::size_t i = 0; i < samples; ++i) {
    state.have_setpoint = false;
    const auto t0 = std::chrono::steady_clock::now();
    core::Step(w.scene.tables, c.config, state, c.input, out);
    benchmark::DoNotOptimize(out);
    s[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  std::sort(s.begin(), s.end());
  return {s[samples / 2], s[std::min(samples - 1, samples * 99 / 100)], s.back()};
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

int Run(int argc, char** argv) {
  Options opt = ParseOptions(argc, argv);
  if (opt.help) {
    std::cout << "usage: stickslip-bench [--site FILE (--machine FILE | --synthetic-machine)] [--voxel M]\n"
                 "                       [--synthetic] [--smoke]\n"
                 "                       [--report FILE.md] [--write-image FILE.img]\n"
                 "                       [--benchmark_... (Google Benchmark flags)]\n";
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;

  World w;
  const auto t0 = std::chrono::steady_clock::now();
  if (!opt.site.empty() && !opt.synthetic) {
    w.scene = tools::bench::BuildReferenceScene(opt.site, opt.machine, opt.voxel_m);
  } else {
    w.scene = tools::bench::BuildSyntheticScene(opt.voxel_m > 0 ? opt.voxel_m : 0.15);
  }
  const auto t1 = std::chrono::steady_clock::now();
  w.cases = tools::bench::FindCases(w.scene);
  const auto t2 = std::chrono::steady_clock::now();
  w.peer = std::make_unique<FclPeer>(w.scene, w.scene.solids, w.scene.k_m);
  w.mesh_peer = std::make_unique<FclPeer>(w.scene, w.scene.mesh_solids, w.scene.k_m);
  // Smoke runs (debug, sanitizers) refine to 4 ρ so they stay quick.
  w.fine_peer =
      std::make_unique<FclPeer>(w.scene,
                                tools::bench::RefineMeshes(w.scene.mesh_solids, w.scene.tables.map.geometry().voxel_um *
                                                                                    1e-6 * (opt.smoke ? 4 : 1)),
                                w.scene.k_m);
  w.worst_spheres = tools::bench::PlaceSpheres(w.scene.tables, w.cases.worst.input.measured);
  w.nominal_spheres = tools::bench::PlaceSpheres(w.scene.tables, w.cases.nominal.input.measured);
  if (!opt.write_image.empty()) {
    const std::vector<std::uint8_t> bytes = tools::bench::ImageBytes(w.scene);
    tools::WriteFileAtomically(opt.write_image, bytes.data(), bytes.size());
  }
  const auto t3 = std::chrono::steady_clock::now();
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };

  std::ostringstream md;
  md << "## Scene\n\n"
     << SceneSummary(w) << "- setup, wall clock: scene " << Time(secs(t0, t1)) << ", finding the cycles "
     << Time(secs(t1, t2)) << ", FCL objects " << Time(secs(t2, t3)) << "\n\n";
  md << "## Cycles\n\n";
  for (const CycleCase* c : {&w.cases.nominal, &w.cases.sticky, &w.cases.worst}) {
    md << "- " << CaseLine(*c) << "\n  (" << c->note << ")\n";
  }
  std::cout << md.str();

  int failures = 0;
  const std::uint32_t bucket_spheres = w.scene.tables.model.links[core::kLinkBucket].sphere_count;
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) {
      std::cerr << "CHECK FAILED: " << what << "\n";
      ++failures;
    }
  };
  require(w.cases.nominal.output.telemetry.outcome == core::FilterOutcome::kFree, "nominal cycle is free");
  require(w.cases.sticky.output.telemetry.outcome == core::FilterOutcome::kStuck, "sticky cycle stops");
  require(w.cases.worst.output.telemetry.contact_spheres == bucket_spheres,
          "worst case has every bucket sphere in contact");
  for (const CycleCase* c : {&w.cases.nominal, &w.cases.sticky, &w.cases.worst}) {
    require(c->output.telemetry.voxel_reads <= core::MaxVoxelReadsPerCycle(w.scene.tables.model),
            c->name + ": voxel reads within the documented bound");
  }

  std::vector<core::JointAngles> configurations = {w.cases.nominal.input.measured, w.cases.sticky.input.measured,
                                                   w.cases.worst.input.measured, w.cases.approach};
  for (const auto& q : tools::bench::RandomConfigurations(w.scene.tables.kinematics, opt.smoke ? 12 : 60, 6)) {
    configurations.push_back(q);
  }
  const tools::bench::FastPathCheck fast =
      tools::bench::CheckClearanceFastPath(w.scene, configurations, opt.smoke ? 3000 : 20000, 11);
  std::cout << "clearance fast path vs the plain formula: " << fast.spheres_compared << " spheres, " << fast.mismatches
            << " mismatches (" << fast.in_map << " of them in the map)\n";
  require(fast.mismatches == 0, "core/clearance's fast path equals the plain formula (" + fast.first_mismatch + ")");

  std::ostringstream mc;
  mc << "\n## Conservativeness against FCL's exact distances\n\n";
  for (const auto& [label, peer] : {std::pair<std::string, FclPeer*>{"primitives (P)", w.peer.get()},
                                    std::pair<std::string, FclPeer*>{"meshes (M)", w.mesh_peer.get()},
                                    std::pair<std::string, FclPeer*>{"fine meshes (F)", w.fine_peer.get()}}) {
    // The fine meshes cost FCL about a second per configuration: the cases only.
    const bool fine = peer == w.fine_peer.get();
    const ConservativenessResult cons = CheckConservative(
        w, *peer,
        fine ? std::vector<core::JointAngles>(configurations.begin(), configurations.begin() + 4) : configurations);
    mc << "- FCL " << label << ": " << cons.spheres_checked << " sphere clearances at " << cons.configurations
       << (fine ? " configurations (the cases)" : " configurations (the cases and seeded random ones)")
       << ": violations (ours > FCL) " << cons.violations << "; smallest margin FCL − ours "
       << Fmt("%.4f", cons.smallest_margin_m) << " m; largest gap (FCL > 1 mm, code neither 0 nor saturated) "
       << Fmt("%.4f", cons.largest_gap_m) << " m at " << cons.largest_gap_where
       << "; configurations where FCL's inflated check collides but ours says f_r >= k: " << cons.boolean_disagreements
       << "\n";
    require(cons.violations == 0,
            "FCL " + label + ": our clearance <= FCL's exact distance for every sphere (" + cons.first_violation + ")");
    require(cons.boolean_disagreements == 0, "FCL " + label + ": its inflated check never finds a contact ours misses");
  }
  const core::VoxelGridGeometry& g = w.scene.tables.map.geometry();
  mc << "- the error budget of the estimate (core/clearance/clearance.hpp): ρ√3 + δ + 1 µm = "
     << Fmt("%.4f", (std::sqrt(3.0) * g.voxel_um + g.code_step_um + 1) * 1e-6)
     << " m, plus the map's measured slack beyond δ\n";
  std::cout << mc.str();
  md << mc.str();

  RegisterBenchmarks(w, opt.smoke);
  CapturingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const double fk = reporter.Seconds("ours/forward_kinematics_all_spheres");
  const double clearance = reporter.Seconds("ours/clearance_whole_model");
  const double nominal = reporter.Seconds("ours/cycle_nominal");
  const double sticky = reporter.Seconds("ours/cycle_sticky_stop");
  const double worst = reporter.Seconds("ours/cycle_worst_case_slippery");
  struct PeerTimes {
    double distance, check, check_nominal;
  };
  auto peer_times = [&](const std::string& prefix) {
    return PeerTimes{reporter.Seconds(prefix + "/distance_per_sphere"),
                     reporter.Seconds(prefix + "/inflated_broadphase_check"),
                     reporter.Seconds(prefix + "/inflated_broadphase_check_nominal")};
  };
  const PeerTimes fp = peer_times("fcl");
  const PeerTimes fm = peer_times("fcl_mesh");
  const PeerTimes ff = peer_times("fcl_fine");
  const std::size_t spread_samples = opt.smoke ? 50 : 20000;
  const Spread spread = MeasureSpread(w, w.cases.worst, spread_samples);

  std::ostringstream mt;
  const std::uint32_t n = w.scene.sphere_count();
  auto row = [&](const std::string& what, double ours, double p, double m, double f) {
    mt << "| " << what << " | " << Time(ours) << " | " << Time(p) << " | " << Ratio(p, ours) << " | " << Time(m)
       << " | " << Ratio(m, ours) << " | " << Time(f) << " | " << Ratio(f, ours) << " |\n";
  };
  mt << "\n## Side by side (one run, mean CPU time per call)\n\n"
     << "| what | ours | FCL (P) | (P) / ours | FCL (M) | (M) / ours | FCL (F) | (F) / ours |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  row("clearance of all " + std::to_string(n) + " spheres vs per-sphere `fcl::distance` (worst-case joints)", clearance,
      fp.distance, fm.distance, ff.distance);
  row("**full cycle, worst-case slippery** vs one inflated broadphase check (same joints)", worst, fp.check, fm.check,
      ff.check);
  row("**full cycle, worst-case slippery** vs per-sphere distances (same joints)", worst, fp.distance, fm.distance,
      ff.distance);
  row("full cycle, nominal vs one inflated broadphase check (nominal joints)", nominal, fp.check_nominal,
      fm.check_nominal, ff.check_nominal);
  row("full cycle, sticky stop vs one inflated broadphase check (worst-case joints)", sticky, fp.check, fm.check,
      ff.check);
  mt << "| forward kinematics: 5 link frames and all " << n << " sphere centres | " << Time(fk) << " | | | | | | |\n"
     << "\nFCL's check includes moving its " << n << " sphere objects and updating the broadphase tree, as one "
     << "check per cycle must; ours includes forward and inverse kinematics. Worst-case cycle over " << spread_samples
     << " separately timed steps (wall clock): median " << Time(spread.p50_s) << ", p99 " << Time(spread.p99_s)
     << ", max " << Time(spread.max_s) << ".\n";
  const tools::bench::MapTiming& mtm = w.scene.map_timing;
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
  auto verdict = [](double peer_s, double ours_s, double target) {
    return peer_s > 0 && ours_s > 0 && peer_s / ours_s >= target ? "yes" : "no";
  };
  mt << "\n## Time targets\n\n"
     << "| target | FCL (P) | met | FCL (M) | met | FCL (F) | met |\n|---|---|---|---|---|---|---|\n"
     << "| worst-case cycle ≥ 300× faster than FCL's boolean check | " << Ratio(fp.check, worst) << " | "
     << verdict(fp.check, worst, 300) << " | " << Ratio(fm.check, worst) << " | " << verdict(fm.check, worst, 300)
     << " | " << Ratio(ff.check, worst) << " | " << verdict(ff.check, worst, 300) << " |\n"
     << "| worst-case cycle ≥ 10,000× faster than FCL's distances | " << Ratio(fp.distance, worst) << " | "
     << verdict(fp.distance, worst, 10000) << " | " << Ratio(fm.distance, worst) << " | "
     << verdict(fm.distance, worst, 10000) << " | " << Ratio(ff.distance, worst) << " | "
     << verdict(ff.distance, worst, 10000) << " |\n";
  std::cout << mt.str();
  md << mt.str();
  if (opt.smoke) std::cout << "(smoke mode: one iteration each; times are not meaningful)\n";

  if (!opt.report.empty()) tools::WriteFileAtomically(opt.report, md.str());
  if (failures) {
    std::cerr << failures << " check(s) failed\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
