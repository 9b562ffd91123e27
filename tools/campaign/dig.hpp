// One campaign dig: a reference scenario made noisy from a seed (operator
// error, plant noise and lag, phase durations), run through the firmware's
// own loop, and judged on what the campaign report counts.
#pragma once

#include <cstdint>
#include <string>

#include "tools/sim/scenario.hpp"

namespace tools::campaign {

// How far a dig strays from the reference scenario; every draw is uniform.
struct Noise {
  double direction_deg = 30;    // operator error: direction turned by up to ±30°
  double magnitude = 0.5;       // ... and magnitude scaled by 1 ± 0.5
  double noise_deg_max = 0.02;  // plant: ± uniform encoder noise, drawn in [0, max]
  double lag_min_s = 0.03;      // plant: first-order hydraulic lag, drawn in [min, max]
  double lag_max_s = 0.10;
  double duration_spread = 0.2;  // each phase's duration scaled by 1 ± spread
};

// The reference scenario made noisy for `seed` (>= 1). The operator error
// takes `seed` itself, as stickslip-sim sweep does; the rest is drawn from
// mt19937_64, whose sequence the standard fixes, so a seed means the same
// dig on every host.
sim::Scenario Randomise(const sim::Scenario& reference, std::uint64_t seed, const Noise& noise);

// The reference scenario file with the noisy dig's draws written in, so that
// `stickslip-sim run --scenario` on it replays the dig (with its pictures).
std::string NoisyScenarioJson(const std::string& reference_path, const sim::Scenario& noisy);

struct DigResult {
  std::string stencil;
  std::uint64_t seed = 0;
  bool tables_valid = false;
  double k_m = 0;
  double lag_s = 0, noise_deg = 0, duration_s = 0;  // what the seed drew
  std::size_t cycles = 0;
  std::size_t safe_state_cycles = 0;  // cycles with a latched fault
  double beyond_stencil_m3 = 0;       // soil dug beyond the stencil
  double beyond_tolerance_m3 = 0;
  double teeth_penetration_m = 0;    // > 0: the teeth entered the stencil
  double sticky_min_estimate_m = 0;  // the controller's clearance estimate
  double sticky_min_true_m = 0;      // exact geometry
  double target_fraction = 0;
  double min_target_fraction = 0;
  double longest_stop_s = 0;  // commanded to move, bucket still
  bool shape_within_tolerance = false;
  // A violation: soil dug beyond the stencil's tolerance, or the teeth inside it.
  bool StencilViolated() const;
  // A sticky link closer than k, on exact geometry.
  bool IncursionBelowK() const;
};

// The bucket counts as stopped below this speed while the operator commands
// a translation; a stop this long or longer is a stall.
inline constexpr double kStoppedSpeed_m_per_s = 0.01;
inline constexpr double kStallStop_s = 5.0;
bool Stalled(const DigResult& r);

struct DigInputs {
  std::string stencil, tables, scenario, machine, site;
  std::uint64_t seed = 1;
  Noise noise;
};

DigResult RunDig(const DigInputs& in);

// One tab-separated line per dig, and the header naming its columns.
std::string TsvHeader();
std::string TsvLine(const DigResult& r);

}  // namespace tools::campaign
