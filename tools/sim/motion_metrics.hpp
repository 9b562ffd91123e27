// How the bucket moved, from the trace's true teeth path: what the operator
// feels of the filter. Fractional λ (core/filter/approach_band.hpp) is meant
// to slow the approach to a surface; these figures measure it.
#pragma once

#include <cstddef>
#include <optional>

#include "tools/sim/run_trace.hpp"

namespace tools::sim {

struct MotionMetrics {
  // The first cycle in contact: the bucket below k + 1 cm by telemetry, or
  // a slide, a stop or contact spheres reported. None in a run without one.
  std::optional<std::size_t> first_contact_cycle;
  double first_contact_s = 0;
  // The teeth's speed over the 5 cycles before first contact (m/s), and its
  // vertical part (down +).
  double approach_speed_m_per_s = 0;
  double approach_descent_m_per_s = 0;
  // The teeth path's third difference over the whole run (m/s³): RMS and
  // the largest. Cycles in the safe state are left out (the plant holds).
  double jerk_rms_m_per_s3 = 0;
  double jerk_max_m_per_s3 = 0;
  // Cycles whose command the approach band slowed (telemetry approach_scale < 1000).
  std::size_t slowed_cycles = 0;
};

MotionMetrics ComputeMotionMetrics(const RunTrace& trace);

}  // namespace tools::sim
