// Angles along a joint's range (core/kinematics/joint_range.hpp), where a
// range reaches the wrap at ±180° as the reference bucket's does (-180° to
// 30°): a target just past that limit stops at it, never at the other limit,
// and no joint turns the long way round.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "core/kinematics/excavator_kinematics.hpp"
#include "core/kinematics/joint_range.hpp"
#include "test_tables.hpp"

namespace {

using core::BinaryAngle;

BinaryAngle Deg(double d) { return core::AngleFromMillidegrees(static_cast<std::int32_t>(std::lround(d * 1000))); }
constexpr BinaryAngle kMinus180 = {INT32_MIN};

core::JointRange Range(double lo_deg, double hi_deg) {
  core::ExcavatorParams p{};
  p.joint_min[0] = lo_deg <= -180 ? kMinus180 : Deg(lo_deg);
  p.joint_max[0] = hi_deg >= 180 ? BinaryAngle{INT32_MAX} : Deg(hi_deg);
  return core::RangeOf(p, 0);
}

TEST(JointRange, ATargetJustPastTheMinus180LimitStopsAtThatLimit) {
  const core::JointRange bucket = Range(-180, 30);
  bool clipped = false;
  // -180.3° is +179.7° as a binary angle: far past 30° as a plain number.
  EXPECT_EQ(core::StepWithinRange(bucket, Deg(-179.92), Deg(-180.3), clipped), kMinus180);
  EXPECT_TRUE(clipped);
  clipped = false;
  EXPECT_EQ(core::StepWithinRange(bucket, Deg(29.9), Deg(30.5), clipped), Deg(30));
  EXPECT_TRUE(clipped);
  clipped = false;
  EXPECT_EQ(core::StepWithinRange(bucket, Deg(-100), Deg(-99), clipped), Deg(-99));
  EXPECT_EQ(core::StepWithinRange(bucket, Deg(-179.5), kMinus180, clipped), kMinus180);
  EXPECT_FALSE(clipped);
  // The short way from -179.9° to 29° crosses the arc outside the range:
  // the joint stops at the limit it meets instead of turning 209° the other way.
  EXPECT_EQ(core::StepWithinRange(bucket, Deg(-179.9), Deg(29), clipped), kMinus180);
  EXPECT_TRUE(clipped);
}

TEST(JointRange, OffsetsAreOrderedAcrossTheWrapAndStepsFollowTheRange) {
  const core::JointRange bucket = Range(-180, 30);
  // A reading a hair past -180° lies just below the lower limit's offset.
  EXPECT_LT(core::OffsetInRange(bucket, Deg(-180.01)), bucket.lo_offset);
  EXPECT_GT(core::OffsetInRange(bucket, Deg(-180.01)), bucket.lo_offset - (std::int64_t{1} << 24));
  EXPECT_GT(core::OffsetInRange(bucket, Deg(30.01)), bucket.hi_offset);
  // From -170° to 25° along the range is +195°, not the -165° of the wrap.
  EXPECT_EQ(core::JointStep(bucket, Deg(-170), Deg(25)), std::int64_t{Deg(25).raw} - Deg(-170).raw);
  EXPECT_GT(core::JointStep(bucket, Deg(-170), Deg(25)), std::int64_t{1} << 31);
}

TEST(JointRange, AWholeTurnRotatesFreelyAndANearlyWholeOneStopsAtItsGap) {
  const core::JointRange swing = Range(-180, 180);
  ASSERT_TRUE(swing.whole_turn);
  bool clipped = false;
  EXPECT_EQ(core::StepWithinRange(swing, Deg(179.9), Deg(-179.9), clipped), Deg(-179.9));
  EXPECT_FALSE(clipped);
  EXPECT_NEAR(static_cast<double>(core::JointStep(swing, Deg(179.9), Deg(-179.9))), Deg(0.2).raw, 2);  // the short way
  // A 0.01° gap at 180°: a target across it stops at the near limit rather
  // than sending the joint round the other way.
  const core::JointRange gap = Range(-180, 179.99);
  ASSERT_FALSE(gap.whole_turn);
  EXPECT_EQ(core::StepWithinRange(gap, Deg(179.98), Deg(-179.995), clipped), Deg(179.99));
  EXPECT_TRUE(clipped);
}

TEST(JointRange, InverseKinematicsNeverTakesTheBucketPastMinus180) {
  core::ExcavatorParams p = test_support::TestExcavatorParams();
  p.joint_min[core::kBucket] = kMinus180;
  core::JointAngles q{};
  q.q[core::kBoom] = Deg(20);
  q.q[core::kStick] = Deg(-90);
  q.q[core::kBucket] = Deg(-179.8);
  const core::ExcavatorPoses fk = core::ForwardKinematics(p, q);
  // An attitude 0.5° further curled wants the bucket at -180.3°.
  const core::IkResult ik = core::InverseKinematics(p, fk.teeth_um, core::SubWrap(fk.attitude, Deg(0.5)), q);
  EXPECT_EQ(ik.status, core::IkStatus::kClipped);
  EXPECT_EQ(ik.q.q[core::kBucket], kMinus180);
}

}  // namespace
