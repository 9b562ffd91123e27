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
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/clearance/clearance.hpp"
#include "core/cycle/controller.hpp"
#include "core/kinematics/excavator_kinematics.hpp"
#include "tools/bench/bench_report.hpp"
#include "tools/bench/bench_world.hpp"
#include "tools/bench/cases.hpp"
#include "tools/bench/conservativeness.hpp"
#include "tools/bench/fast_path_check.hpp"
#include "tools/bench/fcl_peer.hpp"
#include "tools/bench/scene.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace {

using tools::bench::BenchTimes;
using tools::bench::CheckTally;
using tools::bench::CycleCase;
using tools::bench::FclPeer;
using tools::bench::PeerTimes;
using tools::bench::SetupTimes;
using tools::bench::Spread;
using tools::bench::World;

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

// Microseconds; in smoke mode one iteration each.
void Configure(benchmark::internal::Benchmark* b, bool smoke) {
  b->Unit(benchmark::kMicrosecond);
  if (smoke) b->Iterations(1);
}

// Forward kinematics of every sphere and the whole model's clearance, at the
// worst case's joints.
void RegisterOurPieces(World& w, bool smoke) {
  auto once = [smoke](benchmark::internal::Benchmark* b) { Configure(b, smoke); };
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
}

// One full step of each constructed cycle, from a fresh controller state.
void RegisterOurCycles(World& w, bool smoke) {
  auto once = [smoke](benchmark::internal::Benchmark* b) { Configure(b, smoke); };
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
}

// FCL's per-sphere distances and inflated check, on each of its three
// representations.
void RegisterFclQueries(World& w, bool smoke) {
  auto once = [smoke](benchmark::internal::Benchmark* b) { Configure(b, smoke); };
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
}

void RegisterBenchmarks(World& w, bool smoke) {
  RegisterOurPieces(w, smoke);
  RegisterOurCycles(w, smoke);
  RegisterFclQueries(w, smoke);
}

// The worst case's latency over single, separately timed steps.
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

// The scene, its cycles, the FCL peers and the spheres the FCL benchmarks
// place; --write-image writes the scene's table image.
SetupTimes BuildWorld(const Options& opt, World& w) {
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
  return {secs(t0, t1), secs(t1, t2), secs(t2, t3)};
}

// The constructed cycles are what they claim, within the documented bound.
void CheckCases(const World& w, CheckTally& checks) {
  const std::uint32_t bucket_spheres = w.scene.tables.model.links[core::kLinkBucket].sphere_count;
  checks.Require(w.cases.nominal.output.telemetry.outcome == core::FilterOutcome::kFree, "nominal cycle is free");
  checks.Require(w.cases.sticky.output.telemetry.outcome == core::FilterOutcome::kStuck, "sticky cycle stops");
  checks.Require(w.cases.worst.output.telemetry.contact_spheres == bucket_spheres,
                 "worst case has every bucket sphere in contact");
  for (const CycleCase* c : {&w.cases.nominal, &w.cases.sticky, &w.cases.worst}) {
    checks.Require(c->output.telemetry.voxel_reads <= core::MaxVoxelReadsPerCycle(w.scene.tables.model),
                   c->name + ": voxel reads within the documented bound");
  }
}

// The four cases' joints first (the fine FCL meshes are checked at these
// only), then seeded random configurations.
std::vector<core::JointAngles> CheckedConfigurations(const World& w, bool smoke) {
  std::vector<core::JointAngles> configurations = {w.cases.nominal.input.measured, w.cases.sticky.input.measured,
                                                   w.cases.worst.input.measured, w.cases.approach};
  for (const auto& q : tools::bench::RandomConfigurations(w.scene.tables.kinematics, smoke ? 12 : 60, 6)) {
    configurations.push_back(q);
  }
  return configurations;
}

void CheckFastPath(const World& w, const std::vector<core::JointAngles>& configurations, bool smoke,
                   CheckTally& checks) {
  const tools::bench::FastPathCheck fast =
      tools::bench::CheckClearanceFastPath(w.scene, configurations, smoke ? 3000 : 20000, 11);
  std::cout << "clearance fast path vs the plain formula: " << fast.spheres_compared << " spheres, " << fast.mismatches
            << " mismatches (" << fast.in_map << " of them in the map)\n";
  checks.Require(fast.mismatches == 0,
                 "core/clearance's fast path equals the plain formula (" + fast.first_mismatch + ")");
}

BenchTimes ReadTimes(const CapturingReporter& reporter) {
  auto peer_times = [&](const std::string& prefix) {
    return PeerTimes{reporter.Seconds(prefix + "/distance_per_sphere"),
                     reporter.Seconds(prefix + "/inflated_broadphase_check"),
                     reporter.Seconds(prefix + "/inflated_broadphase_check_nominal")};
  };
  return {reporter.Seconds("ours/forward_kinematics_all_spheres"),
          reporter.Seconds("ours/clearance_whole_model"),
          reporter.Seconds("ours/cycle_nominal"),
          reporter.Seconds("ours/cycle_sticky_stop"),
          reporter.Seconds("ours/cycle_worst_case_slippery"),
          peer_times("fcl"),
          peer_times("fcl_mesh"),
          peer_times("fcl_fine")};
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
  const SetupTimes setup = BuildWorld(opt, w);
  std::ostringstream md;
  md << SceneAndCyclesSection(w, setup);
  std::cout << md.str();

  CheckTally checks;
  CheckCases(w, checks);
  const std::vector<core::JointAngles> configurations = CheckedConfigurations(w, opt.smoke);
  CheckFastPath(w, configurations, opt.smoke, checks);
  const std::string mc = ConservativenessSection(w, configurations, checks);
  std::cout << mc;
  md << mc;

  RegisterBenchmarks(w, opt.smoke);
  CapturingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const BenchTimes times = ReadTimes(reporter);
  const std::size_t spread_samples = opt.smoke ? 50 : 20000;
  const Spread spread = MeasureSpread(w, w.cases.worst, spread_samples);
  const std::string mt = TimingSections(w, times, spread_samples, spread);
  std::cout << mt;
  md << mt;
  if (opt.smoke) std::cout << "(smoke mode: one iteration each; times are not meaningful)\n";

  if (!opt.report.empty()) tools::WriteFileAtomically(opt.report, md.str());
  if (checks.failures()) {
    std::cerr << checks.failures() << " check(s) failed\n";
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
