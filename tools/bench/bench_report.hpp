// stickslip-bench's report: the Markdown sections it prints and writes to
// --report, and the units they use.
#pragma once

#include <cstddef>
#include <string>

#include "tools/bench/bench_world.hpp"

namespace tools::bench {

std::string Fmt(const char* format, double v);

// Human units for a time in seconds ("n/a" for none).
std::string Time(double s);

// peer_s / ours_s as "12.3×" ("n/a" if either is missing).
std::string Ratio(double peer_s, double ours_s);

// Wall-clock seconds of the setup steps before any runs.
struct SetupTimes {
  double scene_s = 0, cases_s = 0, fcl_s = 0;
};

// "## Scene" and "## Cycles": what is measured and the constructed cycles.
std::string SceneAndCyclesSection(const World& w, const SetupTimes& setup);

// One FCL representation's mean CPU times per call.
struct PeerTimes {
  double distance, check, check_nominal;
};

// Mean CPU time per call of every benchmark, as the report reads them.
struct BenchTimes {
  double fk, clearance, nominal, sticky, worst;
  PeerTimes fp, fm, ff;  // primitives, meshes, fine meshes
};

// Per-cycle latency spread of a case over many single, separately timed steps.
struct Spread {
  double p50_s = 0, p99_s = 0, max_s = 0;
};

// The side-by-side table, the table generation times and the time targets.
std::string TimingSections(const World& w, const BenchTimes& times, std::size_t spread_samples, const Spread& spread);

}  // namespace tools::bench
