// The controller step on its own: faults, the latched safe state and its
// acknowledgement, the no-tunnelling bound, joint limits, work bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>

#include "core/clearance/cluster_bounds.hpp"
#include "core/clearance/self_clearance.hpp"
#include "core/cycle/controller.hpp"
#include "core/kinematics/excavator_kinematics.hpp"
#include "test_tables.hpp"

namespace {

// A link report as the operator link would give it in that state.
core::link::LinkReport LinkOf(core::link::LinkState state) {
  core::link::LinkReport r{};
  r.state = state;
  r.last_good_age_us = state == core::link::LinkState::kTimedOut ? 250000u : 0u;
  return r;
}

core::BinaryAngle Deg(double d) {
  return core::AngleFromMillidegrees(static_cast<std::int32_t>(std::lround(d * 1000)));
}

const test_support::TestTables& FreeTables() {
  // Nothing nearby: the only obstacle is far below the map's floor region.
  static const auto t =
      test_support::MakeTables(test_support::TestContents({}, [](double, double, double z) { return z + 4.9; }));
  return t;
}

const test_support::TestTables& CornerTables() {
  static const auto t =
      test_support::MakeTables(test_support::TestContents({}, test_support::CornerStencil(8.0, -1.8, 4.0)));
  return t;
}

core::JointAngles Start() {
  core::JointAngles q{};
  q.q[0] = Deg(0);
  q.q[1] = Deg(20);
  q.q[2] = Deg(-100);
  q.q[3] = Deg(-10);  // teeth pointing down, as an operator digs a corner
  return q;
}

struct Harness {
  const test_support::TestTables& tables;
  core::ControllerConfig config = core::DefaultControllerConfig();
  core::ControllerState state{};
  core::JointAngles joints = Start();
  std::uint64_t time_us = 0;

  explicit Harness(const test_support::TestTables& t) : tables(t) {
    EXPECT_EQ(core::InitController(tables.view, config, state), core::Status::kOk);
  }

  // One cycle with an ideal plant: the joints reach the setpoint.
  core::CycleOutput Cycle(const core::OperatorCommand& cmd, bool joints_valid = true,
                          core::link::LinkState link = core::link::LinkState::kOk) {
    core::CycleInput in{joints, joints_valid, cmd, LinkOf(link), time_us};
    core::CycleOutput out{};
    core::Step(tables.view, config, state, in, out);
    if (out.motion_enabled) joints = out.setpoint;
    time_us += config.period_us;
    return out;
  }
};

core::OperatorCommand Cmd(int reach, int swing, int lift, int curl, bool ack = false) {
  return {static_cast<std::int16_t>(reach), static_cast<std::int16_t>(swing), static_cast<std::int16_t>(lift),
          static_cast<std::int16_t>(curl), ack};
}

TEST(Controller, FreeCommandMovesTheTeethByTheCommandedAmount) {
  Harness h(FreeTables());
  const auto before = core::ForwardKinematics(h.tables.view.kinematics, h.joints);
  const auto out = h.Cycle(Cmd(1000, 0, 0, 0));
  ASSERT_EQ(out.telemetry.outcome, core::FilterOutcome::kFree);
  const auto after = core::ForwardKinematics(h.tables.view.kinematics, h.joints);
  // Full reach at 0.5 m/s for 10 ms: 5 mm outwards, along +x at swing 0.
  EXPECT_NEAR(after.teeth_um.x - before.teeth_um.x, 5000, 40);
  EXPECT_NEAR(after.teeth_um.z - before.teeth_um.z, 0, 40);
  EXPECT_EQ(out.telemetry.commanded_um, out.telemetry.filtered_um);
}

TEST(Controller, NeutralJoystickHoldsTheSetpointExactly) {
  Harness h(FreeTables());
  const core::JointAngles start = h.joints;
  for (int i = 0; i < 100; ++i) h.Cycle(Cmd(0, 0, 0, 0));
  EXPECT_EQ(h.joints, start);  // no IK round-trip drift at rest
}

TEST(Controller, SafeStateLatchesUntilAcknowledgedAtNeutral) {
  Harness h(FreeTables());
  // A sensor fault latches the safe state.
  auto out = h.Cycle(Cmd(500, 0, 0, 0), /*joints_valid=*/false);
  EXPECT_FALSE(out.motion_enabled);
  EXPECT_EQ(out.telemetry.fault, core::FaultCode::kSensorFault);
  // It stays latched when the sensor recovers...
  out = h.Cycle(Cmd(500, 0, 0, 0));
  EXPECT_FALSE(out.motion_enabled);
  EXPECT_EQ(out.status, core::CycleStatus::kSafeState);
  // ...and acknowledging while the stick is deflected does not clear it.
  out = h.Cycle(Cmd(500, 0, 0, 0, true));
  EXPECT_FALSE(out.motion_enabled);
  EXPECT_EQ(out.status, core::CycleStatus::kAwaitingNeutral);
  out = h.Cycle(Cmd(500, 0, 0, 0));
  EXPECT_FALSE(out.motion_enabled);
  // Acknowledge at neutral clears it; motion resumes on the next cycle.
  out = h.Cycle(Cmd(0, 0, 0, 0, true));
  EXPECT_EQ(out.telemetry.fault, core::FaultCode::kNone);
  out = h.Cycle(Cmd(500, 0, 0, 0));
  EXPECT_TRUE(out.motion_enabled);
  EXPECT_EQ(out.telemetry.outcome, core::FilterOutcome::kFree);
}

TEST(Controller, ALinkTimeoutOrADegradedLinkLatchesItsFaultUntilAGoodLinkAndAnAcknowledgeAtNeutral) {
  using core::link::LinkState;
  Harness h(FreeTables());
  EXPECT_TRUE(h.Cycle(Cmd(500, 0, 0, 0)).motion_enabled);
  auto out = h.Cycle(Cmd(500, 0, 0, 0), true, LinkState::kTimedOut);
  EXPECT_EQ(out.telemetry.fault, core::FaultCode::kLinkTimeout);
  EXPECT_FALSE(out.motion_enabled);
  // An acknowledgement at neutral does not clear it while the link is down.
  out = h.Cycle(Cmd(0, 0, 0, 0, true), true, LinkState::kTimedOut);
  EXPECT_EQ(out.telemetry.fault, core::FaultCode::kLinkTimeout);
  out = h.Cycle(Cmd(0, 0, 0, 0, true), true, LinkState::kDegraded);
  EXPECT_EQ(out.telemetry.fault, core::FaultCode::kLinkTimeout);  // the first fault stays
  // A good link alone does not either: the operator must acknowledge at neutral.
  out = h.Cycle(Cmd(500, 0, 0, 0));
  EXPECT_FALSE(out.motion_enabled);
  out = h.Cycle(Cmd(0, 0, 0, 0, true));
  EXPECT_EQ(out.telemetry.fault, core::FaultCode::kNone);
  EXPECT_TRUE(h.Cycle(Cmd(500, 0, 0, 0)).motion_enabled);
  out = h.Cycle(Cmd(500, 0, 0, 0), true, LinkState::kDegraded);
  EXPECT_EQ(out.telemetry.fault, core::FaultCode::kLinkDegraded);
  EXPECT_FALSE(out.motion_enabled);
}

TEST(Controller, OutOfRangeCommandsLatchOperatorFault) {
  Harness g(FreeTables());
  core::CycleOutput out{};
  out = g.Cycle(Cmd(1001, 0, 0, 0));
  EXPECT_EQ(out.telemetry.fault, core::FaultCode::kOperatorFault);
  EXPECT_FALSE(out.motion_enabled);
}

TEST(Controller, ImplausibleJointsLatchSensorFault) {
  Harness h(FreeTables());
  h.joints.q[core::kBoom] = Deg(120);  // far outside the boom's limits
  const auto out = h.Cycle(Cmd(0, 0, 0, 0));
  EXPECT_EQ(out.telemetry.fault, core::FaultCode::kSensorFault);
}

// A bucket whose range reaches -180° (the reference machine's, -180° to 30°):
// a reading a hair past the limit is noise at the limit, not an implausible
// +179.98°, and no command takes the setpoint past it into the arc the joint
// cannot reach (joint_range.hpp).
TEST(Controller, ABucketAtItsMinus180LimitStaysPlausibleAndInsideItsRange) {
  static const auto tables = [] {
    tools::ImageContents c = test_support::TestContents({}, [](double, double, double z) { return z + 4.9; });
    c.kinematics->joint_min[core::kBucket] = {INT32_MIN};  // -180°
    return test_support::MakeTables(c);
  }();
  Harness h(tables);
  const core::BinaryAngle hi = tables.view.kinematics.joint_max[core::kBucket];
  h.joints.q[core::kBucket] = Deg(-180.02);  // +179.98° as a binary angle
  EXPECT_EQ(h.Cycle(Cmd(0, 0, 0, 0)).telemetry.fault, core::FaultCode::kNone);
  int limited = 0;
  for (const int curl : {-1000, 1000, -1000}) {
    for (int i = 0; i < 60; ++i) {
      const core::CycleOutput out = h.Cycle(Cmd(0, 0, 0, curl));
      ASSERT_EQ(out.telemetry.fault, core::FaultCode::kNone) << "curl " << curl << " cycle " << i;
      EXPECT_LE(out.setpoint.q[core::kBucket].raw, hi.raw) << "past -180° into the unreachable arc, cycle " << i;
      limited += out.telemetry.status == core::CycleStatus::kJointLimited;
    }
  }
  EXPECT_GT(limited, 0);  // the run reached the -180° limit
}

TEST(Controller, InvalidTablesLatchAForeverSafeState) {
  test_support::TestTables broken = FreeTables();
  broken.view.has_kinematics = false;
  core::ControllerState state{};
  EXPECT_NE(core::InitController(broken.view, core::DefaultControllerConfig(), state), core::Status::kOk);
  EXPECT_EQ(state.latched_fault, core::FaultCode::kTablesInvalid);
  core::CycleOutput out{};
  for (int i = 0; i < 3; ++i) {
    core::Step(broken.view, core::DefaultControllerConfig(), state,
               {Start(), true, Cmd(0, 0, 0, 0, true), LinkOf(core::link::LinkState::kOk), 0}, out);
    EXPECT_FALSE(out.motion_enabled);
    EXPECT_EQ(out.telemetry.fault, core::FaultCode::kTablesInvalid);  // acknowledging cannot clear it
  }
}

TEST(Controller, TablesWithoutKinematicsAreRefusedForControl) {
  // The parser accepts a model-only image (for the tools), with any link
  // count; the controller cannot drive an excavator with it.
  tools::ImageContents c = test_support::TestContents({}, [](double, double, double z) { return z + 4.9; });
  c.kinematics.reset();
  c.links.resize(3);
  const test_support::TestTables model_only = test_support::MakeTables(c);
  ASSERT_FALSE(model_only.view.has_kinematics);
  core::ControllerState state{};
  EXPECT_EQ(core::InitController(model_only.view, core::DefaultControllerConfig(), state),
            core::Status::kFailedPrecondition);
  EXPECT_EQ(state.latched_fault, core::FaultCode::kTablesInvalid);
  EXPECT_EQ(state.status, core::CycleStatus::kSafeState);
}

TEST(Controller, AWrongLinkCountIsRefusedForControl) {
  // Kinematics with other than the excavator's links: the parser refuses
  // such an image, so a view built otherwise is the only way here.
  for (const std::uint32_t links : {core::kExcavatorLinkCount - 1, core::kExcavatorLinkCount + 1}) {
    test_support::TestTables wrong = FreeTables();
    ASSERT_TRUE(wrong.view.has_kinematics);
    wrong.view.model.link_count = links;
    core::ControllerState state{};
    EXPECT_EQ(core::InitController(wrong.view, core::DefaultControllerConfig(), state),
              core::Status::kFailedPrecondition)
        << links;
    EXPECT_EQ(state.latched_fault, core::FaultCode::kTablesInvalid) << links;
    core::CycleOutput out{};
    core::Step(wrong.view, core::DefaultControllerConfig(), state,
               {Start(), true, Cmd(1000, 0, 0, 0), LinkOf(core::link::LinkState::kOk), 0}, out);
    EXPECT_FALSE(out.motion_enabled) << links;
    EXPECT_EQ(out.telemetry.fault, core::FaultCode::kTablesInvalid) << links;
    EXPECT_EQ(out.telemetry.voxel_reads, 0u) << links;  // nothing read with tables it cannot trust
  }
}

TEST(Controller, StickyLinkStopsBeforeK) {
  Harness h(CornerTables());
  // Make the bucket sticky: approaching the wall then stops instead of sliding.
  h.config.link_mode[core::kLinkBucket] = core::LinkMode::kSticky;
  ASSERT_EQ(core::InitController(h.tables.view, h.config, h.state), core::Status::kOk);
  core::FilterOutcome last{};
  for (int i = 0; i < 1500; ++i) last = h.Cycle(Cmd(700, 0, -700, 0)).telemetry.outcome;
  EXPECT_EQ(last, core::FilterOutcome::kStuck);
  EXPECT_GE(h.Cycle(Cmd(700, 0, -700, 0)).telemetry.manipulator_clearance_um, h.config.k_um);
}

TEST(Controller, SlipperyBucketRemovesCurlInContactAndHoldsAttitude) {
  Harness h(CornerTables());
  // Reach out at constant height until the bucket slides on the wall alone.
  for (int i = 0; i < 1000; ++i) h.Cycle(Cmd(700, 0, 0, 0));
  // One curl direction turns the teeth into the stencil: in contact the
  // filter then passes only the translation, so the attitude is held.
  int slid_with_curl = 0;
  for (int curl : {1000, -1000}) {
    Harness probe = h;
    const auto before = core::ForwardKinematics(probe.tables.view.kinematics, probe.joints);
    const auto out = probe.Cycle(Cmd(700, 0, -500, curl));
    const auto after = core::ForwardKinematics(probe.tables.view.kinematics, probe.joints);
    if (out.telemetry.outcome == core::FilterOutcome::kSlid) {
      ++slid_with_curl;
      EXPECT_EQ(after.attitude.raw, before.attitude.raw) << "curl " << curl;
    } else {
      // Free: the curl passed with the rest of the command.
      EXPECT_EQ(out.telemetry.outcome, core::FilterOutcome::kFree) << "curl " << curl;
      EXPECT_NE(after.attitude.raw, before.attitude.raw) << "curl " << curl;
    }
  }
  EXPECT_GE(slid_with_curl, 1);
}

TEST(Controller, NoSphereMovesMoreThanTheStepBoundInOneCycle) {
  Harness h(FreeTables());
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<int> axis(-1000, 1000);
  const auto& view = h.tables.view;
  for (int i = 0; i < 3000; ++i) {
    const core::JointAngles before = h.joints;
    const auto poses_before = core::ForwardKinematics(view.kinematics, before);
    h.Cycle(Cmd(axis(rng), axis(rng), axis(rng), axis(rng)));
    const auto poses_after = core::ForwardKinematics(view.kinematics, h.joints);
    const std::int64_t bound = core::SphereStepBoundUm(h.state, before, h.joints);
    ASSERT_LE(bound, h.config.max_sphere_step_um);
    for (std::uint32_t l = 0; l < view.model.link_count; ++l) {
      for (std::uint32_t s = 0; s < view.model.links[l].sphere_count; ++s) {
        const auto& c = view.model.links[l].spheres[s].centre_um;
        const core::Vec3Um moved = core::Sub(core::Apply(poses_after.link[l], c), core::Apply(poses_before.link[l], c));
        // The bound really bounds the motion (plus FK rounding).
        ASSERT_LE(static_cast<std::int64_t>(core::NormCeilUm(moved)), bound + 10) << "cycle " << i << " link " << l;
      }
    }
  }
}

TEST(Controller, StepBoundRefusesATunnellingStep) {
  Harness h(FreeTables());
  core::JointAngles jump = h.joints;
  jump.q[core::kSwing] = core::AddWrap(jump.q[core::kSwing], Deg(2));  // ~0.3 m at the bucket
  EXPECT_GT(core::SphereStepBoundUm(h.state, h.joints, jump), h.config.max_sphere_step_um);
}

// A step that asks for more than the step bound allows (a long period, a
// full stick) is shortened to fit, in the commanded direction, not refused.
TEST(Controller, AStepBeyondTheBoundIsShortenedToFitNotRefused) {
  Harness h(FreeTables());
  h.config.max_sphere_step_um = 2000;  // full reach asks for 5 mm at the teeth
  ASSERT_EQ(core::InitController(h.tables.view, h.config, h.state), core::Status::kOk);
  for (int i = 0; i < 20; ++i) {
    const core::JointAngles before = h.joints;
    const auto teeth_before = core::ForwardKinematics(h.tables.view.kinematics, before).teeth_um;
    const auto out = h.Cycle(Cmd(1000, 0, 0, 0));
    ASSERT_EQ(out.telemetry.outcome, core::FilterOutcome::kFree) << "cycle " << i;
    ASSERT_TRUE(out.motion_enabled);
    EXPECT_LE(core::SphereStepBoundUm(h.state, before, h.joints), h.config.max_sphere_step_um);
    const auto moved = core::Sub(core::ForwardKinematics(h.tables.view.kinematics, h.joints).teeth_um, teeth_before);
    // Outwards along +x (swing 0), by less than the 2 mm bound, yet moving.
    EXPECT_GT(moved.x, 200) << "cycle " << i;
    EXPECT_LE(moved.x, 2000) << "cycle " << i;
    EXPECT_LT(std::abs(moved.z), moved.x / 4) << "cycle " << i;
  }
}

TEST(Controller, JointLimitIsReportedInStatus) {
  Harness h(FreeTables());
  // Curl the bucket in until the bucket joint reaches its limit.
  bool limited = false;
  for (int i = 0; i < 2000 && !limited; ++i)
    limited = h.Cycle(Cmd(0, 0, 0, 1000)).status == core::CycleStatus::kJointLimited;
  EXPECT_TRUE(limited);
  EXPECT_LE(h.joints.q[core::kBucket].raw, h.tables.view.kinematics.joint_max[core::kBucket].raw);
}

TEST(Controller, TelemetryCountsTheClearancePassesOfEachCycle) {
  Harness h(FreeTables());
  // First cycle at rest: the monitor and the filter's X_m (no setpoint yet).
  EXPECT_EQ(h.Cycle(Cmd(0, 0, 0, 0)).telemetry.clearance_passes, 2);
  // At rest on the last setpoint: its clearance is reused, and it proves the
  // measured configuration clear (the monitor needs no pass).
  EXPECT_EQ(h.Cycle(Cmd(0, 0, 0, 0)).telemetry.clearance_passes, 0);
  // Free motion while tracking: the candidate alone.
  const auto moving = h.Cycle(Cmd(500, 0, 0, 0));
  ASSERT_EQ(moving.telemetry.outcome, core::FilterOutcome::kFree);
  EXPECT_EQ(moving.telemetry.clearance_passes, 1);
  // The safe state runs the monitor alone.
  EXPECT_EQ(h.Cycle(Cmd(500, 0, 0, 0), /*joints_valid=*/false).telemetry.clearance_passes, 1);
}

TEST(Controller, ContactCyclesCountTheirReChecks) {
  Harness h(CornerTables());
  int slides = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto out = h.Cycle(Cmd(700, 0, -700, 0));
    const auto& t = out.telemetry;
    ASSERT_LE(t.clearance_passes, 7);  // monitor, X_m, candidate, at most four re-checks
    if (core::IsSlide(t.outcome)) {
      ++slides;
      ASSERT_GE(t.clearance_passes, 2);  // the candidate and the slide's re-check at least
    }
    if (t.outcome == core::FilterOutcome::kFree) {
      ASSERT_LE(t.clearance_passes, 3);
    }
  }
  EXPECT_GT(slides, 10);
}

TEST(Controller, MonitorLatchesClearanceLostWhenTheMeasuredMachineIsInCollision) {
  Harness h(CornerTables());
  h.config.clearance_fault_um = 0;
  h.config.sensor.enabled = false;  // the jump below would latch kSensorFault (rate) first
  for (int i = 0; i < 20; ++i) h.Cycle(Cmd(0, 0, 0, 0));
  // Near the setpoint, in the clear: proven without a pass, no fault.
  auto out = h.Cycle(Cmd(0, 0, 0, 0));
  EXPECT_EQ(out.telemetry.fault, core::FaultCode::kNone);
  EXPECT_EQ(out.telemetry.clearance_passes, 0);
  // The sensors report the boom far down, the bucket deep in the floor (a
  // plant that did not follow, or a machine pushed): the bound from the last
  // setpoint proves nothing, the monitor evaluates and latches.
  core::JointAngles sunk = h.joints;
  sunk.q[core::kBoom] = h.tables.view.kinematics.joint_min[core::kBoom];
  sunk.q[core::kStick] = h.tables.view.kinematics.joint_max[core::kStick];
  core::CycleInput in{sunk, true, Cmd(0, 0, 0, 0), LinkOf(core::link::LinkState::kOk), h.time_us};
  core::CycleOutput o{};
  core::Step(h.tables.view, h.config, h.state, in, o);
  EXPECT_EQ(o.telemetry.fault, core::FaultCode::kClearanceLost);
  EXPECT_FALSE(o.motion_enabled);
  EXPECT_EQ(o.telemetry.clearance_passes, 1);
  EXPECT_LT(o.telemetry.manipulator_clearance_um, 0);
}

TEST(Controller, VoxelReadsStayWithinTheDocumentedBound) {
  Harness h(CornerTables());
  const std::uint32_t bound = core::MaxVoxelReadsPerCycle(h.state.clearance.model());
  std::uint32_t worst = 0;
  std::mt19937_64 rng(22);
  std::uniform_int_distribution<int> axis(-1000, 1000);
  for (int i = 0; i < 3000; ++i) {
    const auto out = h.Cycle(i < 1500 ? Cmd(700, 0, -700, 0) : Cmd(axis(rng), axis(rng), axis(rng), 0));
    worst = std::max(worst, out.telemetry.voxel_reads);
    ASSERT_LE(out.telemetry.voxel_reads, bound);
  }
  EXPECT_GT(worst, 2 * h.state.clearance.model().TotalSpheres());  // contact cycles do more than the nominal 2N
}

// With every optional feature on (approach band, warning band, three
// self-collision pairs, curl in contact), the reads stay within the bound
// that counts them, over contact pushes with a curl and random commands.
TEST(Controller, VoxelReadsStayWithinTheDocumentedBoundWithEveryFeatureOn) {
  Harness h(CornerTables());
  h.config.approach_band_um = 300000;
  h.config.warning_band_um = 200000;
  h.config.self_collision_pairs = (1U << core::LinkPairIndex(core::kLinkHouse, core::kLinkBucket)) |
                                  (1U << core::LinkPairIndex(core::kLinkTracks, core::kLinkBucket)) |
                                  (1U << core::LinkPairIndex(core::kLinkTracks, core::kLinkStick));
  h.config.curl_in_contact = true;
  ASSERT_EQ(core::InitController(h.tables.view, h.config, h.state), core::Status::kOk);
  const std::uint32_t bound =
      core::MaxVoxelReadsPerCycle(h.state.clearance.model(), core::SlideRule::kMaskThenTangent, true, true);
  EXPECT_GT(bound, core::MaxVoxelReadsPerCycle(h.state.clearance.model()));
  std::uint32_t worst = 0, curled = 0;
  std::mt19937_64 rng(23);
  std::uniform_int_distribution<int> axis(-1000, 1000);
  for (int i = 0; i < 3000; ++i) {
    // The corner push, curling in and out by turns, then random commands.
    const int curl = (i / 100) % 2 == 0 ? -300 : 300;
    const auto out = h.Cycle(i < 1500 ? Cmd(700, 0, -700, curl) : Cmd(axis(rng), axis(rng), axis(rng), axis(rng)));
    worst = std::max(worst, out.telemetry.voxel_reads);
    ASSERT_LE(out.telemetry.voxel_reads, bound) << i;
    curled += core::IsSlide(out.telemetry.outcome) && out.telemetry.command.curl != 0 ? 1 : 0;
  }
  EXPECT_GT(curled, 10U);  // slides with a curl command happened
  EXPECT_GT(worst, 2 * h.state.clearance.model().TotalSpheres());
}

// The cycle's work budget at its smallest (raised to the model's largest
// step): every cycle that starts from its setpoint stays within it, less
// than one cluster over; decisions that do not fit are deferred and
// continued, and the bucket still slides along the corner.
TEST(Controller, EveryCycleStaysWithinItsWorkBudgetAndStillSlides) {
  auto run = [](std::uint32_t budget, std::uint32_t& over, std::uint32_t& deferred, std::uint32_t& slides) {
    Harness h(CornerTables());
    h.config.cycle_work_budget = budget;
    EXPECT_EQ(core::InitController(h.tables.view, h.config, h.state), core::Status::kOk);
    const core::ManipulatorModel& model = h.state.clearance.model();
    const std::uint64_t bucket =
        model.LinkCount() > core::kLinkBucket ? model.links[core::kLinkBucket].sphere_count : 0;
    const std::uint64_t pass = (model.TotalSpheres() + core::ClusterCount(model)) * core::kWorkPerSphereRead +
                               bucket * core::kWorkPerBrickRead + core::kWorkPerPose;
    const std::uint64_t cluster = (1 + core::kClusterSize) * (core::kWorkPerSphereRead + core::kWorkPerBrickRead);
    EXPECT_EQ(h.state.work_budget, std::max(budget, core::MinCycleWorkBudget(model)));
    over = deferred = slides = 0;
    for (int i = 0; i < 3000; ++i) {
      const core::CycleOutput out = h.Cycle(Cmd(700, 0, -700, 0));
      const auto& t = out.telemetry;
      // The monitor and f_r always complete: a cycle that needs both may
      // pass the budget by them; any other stays within one cluster of it.
      EXPECT_LE(out.work_units, std::max<std::uint64_t>(h.state.work_budget, 2 * pass) + cluster) << i;
      over += out.work_units > h.state.work_budget + cluster ? 1 : 0;
      deferred += t.outcome == core::FilterOutcome::kDeferred ? 1 : 0;
      slides += core::IsSlide(t.outcome) ? 1 : 0;
      EXPECT_EQ(h.state.pending.active, t.outcome == core::FilterOutcome::kDeferred) << i;
    }
  };
  std::uint32_t over = 0, deferred = 0, slides = 0;
  run(100000000, over, deferred, slides);  // a budget no cycle reaches
  EXPECT_EQ(deferred, 0U);
  const std::uint32_t unbudgeted_slides = slides;
  run(1, over, deferred, slides);
  std::printf("smallest budget: %u deferred, %u slides (unbudgeted %u), %u over\n", deferred, slides, unbudgeted_slides,
              over);
  EXPECT_GT(deferred, 10U);
  EXPECT_LE(over, 30U);                      // the cycles that start from the measured joints: a handful
  EXPECT_GT(3 * slides, unbudgeted_slides);  // slower, each slide split over about two cycles
}

// A deferred decision is dropped when the operator lets go: the machine
// holds and nothing of the latched command survives.
TEST(Controller, LettingGoDropsADeferredDecision) {
  Harness h(CornerTables());
  h.config.cycle_work_budget = 1;
  ASSERT_EQ(core::InitController(h.tables.view, h.config, h.state), core::Status::kOk);
  bool deferred = false;
  for (int i = 0; i < 3000 && !deferred; ++i) {
    deferred = h.Cycle(Cmd(700, 0, -700, 0)).telemetry.outcome == core::FilterOutcome::kDeferred;
  }
  ASSERT_TRUE(deferred);
  ASSERT_TRUE(h.state.pending.active);
  const core::JointAngles held = h.joints;
  const core::CycleOutput out = h.Cycle(Cmd(0, 0, 0, 0));
  EXPECT_EQ(out.telemetry.outcome, core::FilterOutcome::kFree);
  EXPECT_FALSE(h.state.pending.active);
  EXPECT_EQ(h.state.filter_progress.stage, core::FilterStage::kStart);
  EXPECT_EQ(h.joints, held);
}

TEST(ControllerConfig, EveryFieldIsBounded) {
  using core::ConfigFault;
  const core::ControllerConfig good = core::DefaultControllerConfig();
  ASSERT_EQ(core::ValidateControllerConfig(good), ConfigFault::kNone);
  struct Case {
    const char* what;
    void (*edit)(core::ControllerConfig&);
    ConfigFault fault;
  };
  const Case cases[] = {
      {"k 0", [](core::ControllerConfig& c) { c.k_um = 0; }, ConfigFault::kKOutOfRange},
      {"k negative", [](core::ControllerConfig& c) { c.k_um = -100000; }, ConfigFault::kKOutOfRange},
      {"k above 5 m", [](core::ControllerConfig& c) { c.k_um = 5000001; }, ConfigFault::kKOutOfRange},
      {"period 0", [](core::ControllerConfig& c) { c.period_us = 0; }, ConfigFault::kPeriodOutOfRange},
      {"period 19 us", [](core::ControllerConfig& c) { c.period_us = 19; }, ConfigFault::kPeriodOutOfRange},
      // 14 s: rate * 1000 * period overflowed int64 in Increment.
      {"period 14 s", [](core::ControllerConfig& c) { c.period_us = 14000000; }, ConfigFault::kPeriodOutOfRange},
      {"reach speed negative", [](core::ControllerConfig& c) { c.reach_speed_um_per_s = -1; },
       ConfigFault::kSpeedOutOfRange},
      {"lift speed above 10 m/s", [](core::ControllerConfig& c) { c.lift_speed_um_per_s = 10000001; },
       ConfigFault::kSpeedOutOfRange},
      {"swing speed INT32_MAX", [](core::ControllerConfig& c) { c.swing_speed_um_per_s = INT32_MAX; },
       ConfigFault::kSpeedOutOfRange},
      {"curl rate negative", [](core::ControllerConfig& c) { c.curl_rate_per_s = {-1}; },
       ConfigFault::kCurlRateOutOfRange},
      {"curl rate above 90 deg/s", [](core::ControllerConfig& c) { c.curl_rate_per_s = {(1 << 30) + 1}; },
       ConfigFault::kCurlRateOutOfRange},
      {"sphere step 0", [](core::ControllerConfig& c) { c.max_sphere_step_um = 0; },
       ConfigFault::kSphereStepOutOfRange},
      {"sphere step above k", [](core::ControllerConfig& c) { c.max_sphere_step_um = c.k_um + 1; },
       ConfigFault::kSphereStepOutOfRange},
      {"tracking window negative", [](core::ControllerConfig& c) { c.tracking_window = {-1}; },
       ConfigFault::kTrackingWindowOutOfRange},
      {"tracking window above 90 deg", [](core::ControllerConfig& c) { c.tracking_window = {(1 << 30) + 1}; },
       ConfigFault::kTrackingWindowOutOfRange},
      {"clearance fault negative", [](core::ControllerConfig& c) { c.clearance_fault_um = -1; },
       ConfigFault::kClearanceFaultOutOfRange},
      {"clearance fault above k", [](core::ControllerConfig& c) { c.clearance_fault_um = c.k_um + 1; },
       ConfigFault::kClearanceFaultOutOfRange},
      {"link mode 2", [](core::ControllerConfig& c) { c.link_mode[2] = static_cast<core::LinkMode>(2); },
       ConfigFault::kBadLinkMode},
      {"slide rule 7", [](core::ControllerConfig& c) { c.slide = static_cast<core::SlideRule>(7); },
       ConfigFault::kBadSlideRule},
  };
  for (const Case& c : cases) {
    core::ControllerConfig config = good;
    c.edit(config);
    EXPECT_EQ(core::ValidateControllerConfig(config), c.fault) << c.what;
  }
  // The limits themselves are accepted.
  core::ControllerConfig edge = good;
  edge.k_um = core::kMaxKUm;
  edge.period_us = core::kMaxPeriodUs;
  edge.reach_speed_um_per_s = core::kMaxSpeedUmPerS;
  edge.curl_rate_per_s = {core::kMaxCurlRatePerS};
  edge.max_sphere_step_um = edge.k_um;
  edge.clearance_fault_um = edge.k_um;
  edge.tracking_window = {core::kMaxTrackingWindow};
  EXPECT_EQ(core::ValidateControllerConfig(edge), ConfigFault::kNone);
  edge = good;
  edge.k_um = core::kMinKUm;
  edge.max_sphere_step_um = 1;
  edge.period_us = core::kMinPeriodUs;
  EXPECT_EQ(core::ValidateControllerConfig(edge), ConfigFault::kNone);
  // Every reason has its own name.
  std::set<std::string> names;
  for (int f = 0; f <= static_cast<int>(core::kLastConfigFault); ++f) {
    const std::string name = core::ConfigFaultName(static_cast<ConfigFault>(f));
    EXPECT_NE(name, "unknown") << f;
    names.insert(name);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(core::kLastConfigFault) + 1);
}

TEST(ControllerConfig, ABadConfigurationLatchesItsOwnForeverFault) {
  core::ControllerConfig config = core::DefaultControllerConfig();
  config.period_us = 14000000;  // 14 s
  core::ControllerState state{};
  EXPECT_EQ(core::InitController(FreeTables().view, config, state), core::Status::kInvalidArgument);
  EXPECT_EQ(state.latched_fault, core::FaultCode::kConfigInvalid);  // not kTablesInvalid: the tables are fine
  EXPECT_STREQ(core::FaultCodeName(core::FaultCode::kConfigInvalid), "config_invalid");
  core::CycleOutput out{};
  for (int i = 0; i < 3; ++i) {
    // Full stick and an acknowledgement at neutral: neither moves nor clears.
    core::Step(FreeTables().view, config, state,
               {Start(), true, Cmd(i == 2 ? 0 : 1000, 0, 0, 0, true), LinkOf(core::link::LinkState::kOk), 0}, out);
    EXPECT_FALSE(out.motion_enabled);
    EXPECT_EQ(out.telemetry.fault, core::FaultCode::kConfigInvalid);
    EXPECT_EQ(out.status, core::CycleStatus::kSafeState);
  }
}

TEST(ControllerConfig, SelfPairsBeyondTheImagesLinksAreRefused) {
  core::ControllerConfig config = core::DefaultControllerConfig();
  config.self_collision_pairs = core::LinkPairBit(core::kLinkHouse, core::kLinkBucket);
  core::ControllerState state{};
  EXPECT_EQ(core::InitController(FreeTables().view, config, state), core::Status::kOk);
  EXPECT_EQ(state.clearance.self_pairs(), config.self_collision_pairs);
  config.self_collision_pairs |= core::LinkPairBit(core::kLinkBucket, 5);  // a sixth link the image has not
  EXPECT_EQ(core::ValidateControllerConfig(config), core::ConfigFault::kNone) << "within kMaxLinks";
  EXPECT_EQ(core::ValidateConfigForTables(config, FreeTables().view), core::ConfigFault::kSelfPairsOutOfRange);
  EXPECT_EQ(core::InitController(FreeTables().view, config, state), core::Status::kInvalidArgument);
  EXPECT_EQ(state.latched_fault, core::FaultCode::kConfigInvalid);
}

TEST(ControllerConfig, TheExtremesOfAnAcceptedImageCannotOverflowTheReachBound) {
  // Every length, offset and sphere centre at the limit the image parser
  // accepts (core/tables/tables_view.hpp): InitController's sums stay exact
  // (UBSan watches) and below 2^28 um, as SphereStepBoundUm assumes.
  tools::ImageContents c = test_support::TestContents({}, [](double, double, double z) { return z + 4.9; });
  core::ExcavatorParams& p = *c.kinematics;
  p.boom_foot_x_um = p.boom_foot_z_um = core::image::kMaxBoomOffsetUm;
  p.swing_height_um = -core::image::kMaxBoomOffsetUm;
  p.boom_length_um = p.stick_length_um = p.bucket_length_um = core::image::kMaxLinkLengthUm;
  p.base_position_um = {core::image::kMaxBasePositionUm, -core::image::kMaxBasePositionUm,
                        core::image::kMaxBasePositionUm};
  const std::int32_t m = core::image::kMaxSphereCentreUm;
  for (auto& link : c.links) {
    for (auto& s : link.spheres) s = {{m, -m, m}, core::kMaxSphereRadiusUm};
  }
  const test_support::TestTables t = test_support::MakeTables(c);
  ASSERT_TRUE(t.view.has_kinematics);
  core::ControllerState state{};
  ASSERT_EQ(core::InitController(t.view, core::DefaultControllerConfig(), state), core::Status::kOk);
  const std::int64_t norm = 86602541;  // ceil(sqrt(3) * 50 m)
  const std::int64_t foot = 14142136;  // ceil(sqrt(2) * 10 m)
  EXPECT_GE(state.joint_reach_um[core::kSwing], foot + 2 * core::image::kMaxLinkLengthUm + norm - 2);
  for (const std::int32_t reach : state.joint_reach_um) {
    EXPECT_GT(reach, 0);
    EXPECT_LT(reach, 1 << 28);
  }
  // The bound itself, for the largest joint step there is.
  core::JointAngles from{}, to{};
  for (auto& q : to.q) q = {INT32_MIN};
  EXPECT_GT(core::SphereStepBoundUm(state, from, to), 0);
}

}  // namespace
