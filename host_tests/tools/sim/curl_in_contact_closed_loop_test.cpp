// Curl in slippery contact in closed loop: at the end of the floor pass the
// operator curls the bucket in to fill it while still pulling along the
// floor. With the paper's rule the curl is removed in contact and the fill
// stalls; with curl in contact the curled bucket, its teeth slid along the
// stencil, is re-checked over the whole machine and kept, and the
// guarantees do not move.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/kinematics/excavator_kinematics.hpp"
#include "host_tests/tools/sim/closed_loop_dig.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::int32_t kKUm = 100000;

tools::sim::RunResult Fill(bool curl_in_contact) {
  return closed_loop::Run(closed_loop::CornerTables(), "corner_fill_test.json",
                          [&](tools::sim::Scenario& s) { s.curl_in_contact = curl_in_contact; });
}

// The bucket's exact clearance at joints q: every bucket sphere against the
// corner stencil the test tables were built from, in double precision.
double ExactBucketClearanceM(const core::JointAngles& q) {
  const core::TablesView& t = closed_loop::CornerTables().view;
  const core::ExcavatorPoses fk = core::ForwardKinematics(t.kinematics, q);
  const test_support::DistanceFn stencil = test_support::CornerStencil(8.0, -1.8, 4.0);
  const core::LinkModel& bucket = t.model.links[core::kLinkBucket];
  double best = 1e300;
  for (std::uint32_t i = 0; i < bucket.sphere_count; ++i) {
    const core::Vec3Um c = core::Apply(fk.link[core::kLinkBucket], bucket.spheres[i].centre_um);
    best = std::min(best, stencil(c.x * 1e-6, c.y * 1e-6, c.z * 1e-6) - bucket.spheres[i].radius_um * 1e-6);
  }
  return best;
}

struct FillMetrics {
  double fill_curl_deg = 0;        // the bucket's attitude change over the fill phase
  double curl_in_contact_deg = 0;  // the setpoints' turn in the slides that kept the curl
  bool starts_in_contact = false;  // the fill's first cycle slides
  std::int32_t bucket_min_um = INT32_MAX;
};

double Deg(double rad) { return rad * 180.0 / kPi; }

// The bucket's attitude at a setpoint: boom + stick + bucket, degrees.
double SetpointAttitudeDeg(const core::JointAngles& q) {
  const std::int64_t raw = std::int64_t{q.q[core::kBoom].raw} + q.q[core::kStick].raw + q.q[core::kBucket].raw;
  return static_cast<double>(raw) * 360.0 / 4294967296.0;
}

FillMetrics Measure(const tools::sim::RunResult& r) {
  FillMetrics m;
  const std::size_t fill_phase = r.trace.phases.size() - 1;
  double first_rad = 0, last_rad = 0;
  bool seen = false;
  for (std::size_t i = 1; i < r.trace.samples.size(); ++i) {
    const auto& s = r.trace.samples[i];
    m.bucket_min_um = std::min(m.bucket_min_um, s.telemetry.link_clearance_um[core::kLinkBucket]);
    if (s.phase != fill_phase) continue;
    if (!seen) {
      first_rad = r.trace.samples[i - 1].attitude_rad;
      m.starts_in_contact = core::IsSlide(s.telemetry.outcome);
      seen = true;
    }
    last_rad = s.attitude_rad;
    if (core::IsSlide(s.telemetry.outcome)) {  // the setpoint's turn in a slide: the curl kept in contact
      m.curl_in_contact_deg += std::fabs(SetpointAttitudeDeg(s.telemetry.setpoint) -
                                         SetpointAttitudeDeg(r.trace.samples[i - 1].telemetry.setpoint));
    }
  }
  m.fill_curl_deg = Deg(std::fabs(last_rad - first_rad));
  return m;
}

TEST(CurlInContactClosedLoop, TheFillCurlCompletesInsteadOfStallingAndKeepsTheGuarantees) {
  const tools::sim::RunResult off = Fill(false);
  const tools::sim::RunResult on = Fill(true);
  ASSERT_TRUE(on.tables_valid) << on.tables_error;
  const FillMetrics m_off = Measure(off);
  const FillMetrics m_on = Measure(on);
  std::printf("fill: curl %.1f deg, %.1f of it in contact (paper's rule: %.1f deg, %.1f in contact)\n",
              m_on.fill_curl_deg, m_on.curl_in_contact_deg, m_off.fill_curl_deg, m_off.curl_in_contact_deg);
  // Both fills start with the bucket sliding on the floor.
  ASSERT_TRUE(m_off.starts_in_contact);
  ASSERT_TRUE(m_on.starts_in_contact);
  // The paper's rule removes the curl in contact for the whole phase: the
  // fill stalls. Curl in contact turns the bucket while it slides, lifting
  // it by the curl's reach, until it is clear of the floor, and then the
  // command passes whole.
  EXPECT_LT(m_off.fill_curl_deg, 5.0);
  EXPECT_LT(m_off.curl_in_contact_deg, 0.01);  // no slide kept a curl
  EXPECT_GT(m_on.curl_in_contact_deg, 0.1);    // at least one slide kept the curl, and lifted the bucket clear
  EXPECT_GT(m_on.fill_curl_deg, 30.0);
  // The guarantees: nothing latched, the sticky links and the bucket at or
  // above k at every accepted setpoint.
  for (const auto& s : on.trace.samples) ASSERT_EQ(s.telemetry.fault, core::FaultCode::kNone) << s.telemetry.cycle;
  EXPECT_GE(closed_loop::MinSticky(on), kKUm);
  EXPECT_GE(m_on.bucket_min_um, kKUm);
  EXPECT_GE(m_off.bucket_min_um, kKUm);
  // And in exact geometry: the curled bucket never came within k of the
  // stencil at any setpoint (the map's clearance is conservative).
  double exact_min_m = 1e300;
  for (const auto& smp : on.trace.samples)
    exact_min_m = std::min(exact_min_m, ExactBucketClearanceM(smp.telemetry.setpoint));
  std::printf("bucket's exact clearance, minimum over the run: %.4f m\n", exact_min_m);
  EXPECT_GE(exact_min_m, kKUm * 1e-6);
}

}  // namespace
