#include "tools/sim/motion_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/filter/approach_band.hpp"

namespace tools::sim {
namespace {

constexpr std::size_t kApproachCycles = 5;

bool InContact(const RunTrace& trace, const core::TelemetryRecord& t) {
  const double bucket_m = t.link_clearance_um[core::kLinkBucket] * 1e-6;
  return t.contact_spheres > 0 || core::IsSlide(t.outcome) || t.outcome == core::FilterOutcome::kStuck ||
         bucket_m < trace.k_m + 0.01;
}

}  // namespace

MotionMetrics ComputeMotionMetrics(const RunTrace& trace) {
  MotionMetrics m;
  const std::vector<TraceSample>& s = trace.samples;
  const double dt = trace.period_s;
  if (s.size() < 4 || dt <= 0) return m;
  for (std::size_t c = 1; c < s.size(); ++c) {
    if (s[c].telemetry.approach_scale < core::kApproachScaleFull) ++m.slowed_cycles;
    if (!m.first_contact_cycle && s[c].telemetry.status == core::CycleStatus::kRunning &&
        InContact(trace, s[c].telemetry)) {
      m.first_contact_cycle = c;
    }
  }
  if (m.first_contact_cycle && *m.first_contact_cycle > kApproachCycles) {
    const std::size_t c = *m.first_contact_cycle;
    m.first_contact_s = static_cast<double>(c) * dt;
    const Vec3 d = s[c].teeth_m - s[c - kApproachCycles].teeth_m;
    m.approach_speed_m_per_s = Norm(d) / (kApproachCycles * dt);
    m.approach_descent_m_per_s = -d.z / (kApproachCycles * dt);
  }
  double sum2 = 0;
  std::size_t n = 0;
  for (std::size_t c = 3; c < s.size(); ++c) {
    bool held = false;
    for (std::size_t b = c - 3; b <= c; ++b) held = held || s[b].telemetry.status == core::CycleStatus::kSafeState;
    if (held) continue;
    const Vec3 j =
        (s[c].teeth_m - 3.0 * s[c - 1].teeth_m + 3.0 * s[c - 2].teeth_m - s[c - 3].teeth_m) * (1.0 / (dt * dt * dt));
    const double mag = Norm(j);
    sum2 += mag * mag;
    m.jerk_max_m_per_s3 = std::max(m.jerk_max_m_per_s3, mag);
    ++n;
  }
  if (n > 0) m.jerk_rms_m_per_s3 = std::sqrt(sum2 / static_cast<double>(n));
  return m;
}

}  // namespace tools::sim
