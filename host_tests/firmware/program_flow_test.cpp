// Program-flow monitoring (firmware/program_flow.hpp): only the checkpoints
// of one cycle, each once and in order, give the expected signature; any
// error fails that cycle and the flow for good.
#include "firmware/program_flow.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace {

using firmware::Checkpoint;
using firmware::kCheckpointCount;

std::vector<Checkpoint> InOrder() {
  std::vector<Checkpoint> all;
  for (std::uint32_t i = 0; i < kCheckpointCount; ++i) all.push_back(static_cast<Checkpoint>(i));
  return all;
}

firmware::FlowVerdict RunCycle(firmware::ProgramFlow& flow, const std::vector<Checkpoint>& sequence) {
  for (Checkpoint c : sequence) flow.Pass(c);
  return flow.EndCycle();
}

TEST(ProgramFlow, EveryCycleInOrderChecksOut) {
  firmware::ProgramFlow flow;
  for (int cycle = 0; cycle < 1000; ++cycle) {
    const firmware::FlowVerdict v = RunCycle(flow, InOrder());
    ASSERT_TRUE(v.in_order) << cycle;
    ASSERT_EQ(v.signature, firmware::kExpectedFlowSignature);
    ASSERT_EQ(v.checkpoints, kCheckpointCount);
  }
  EXPECT_FALSE(flow.failed());
}

TEST(ProgramFlow, SkippedCheckpointFails) {
  for (std::uint32_t k = 0; k < kCheckpointCount; ++k) {
    firmware::ProgramFlow flow;
    ASSERT_TRUE(RunCycle(flow, InOrder()).in_order);
    std::vector<Checkpoint> seq = InOrder();
    seq.erase(seq.begin() + k);
    const firmware::FlowVerdict v = RunCycle(flow, seq);
    EXPECT_FALSE(v.in_order) << "skipped " << firmware::CheckpointName(static_cast<Checkpoint>(k));
    EXPECT_EQ(v.checkpoints, kCheckpointCount - 1);
    EXPECT_TRUE(flow.failed());
  }
}

TEST(ProgramFlow, RepeatedSwappedOrForeignCheckpointFails) {
  for (std::uint32_t k = 0; k < kCheckpointCount; ++k) {
    std::vector<Checkpoint> twice = InOrder();
    twice.insert(twice.begin() + k, static_cast<Checkpoint>(k));
    firmware::ProgramFlow a;
    EXPECT_FALSE(RunCycle(a, twice).in_order) << "repeated " << k;

    std::vector<Checkpoint> foreign = InOrder();
    foreign[k] = static_cast<Checkpoint>(kCheckpointCount + 3);
    firmware::ProgramFlow b;
    EXPECT_FALSE(RunCycle(b, foreign).in_order) << "foreign at " << k;
  }
  for (std::uint32_t k = 0; k + 1 < kCheckpointCount; ++k) {
    std::vector<Checkpoint> swapped = InOrder();
    std::swap(swapped[k], swapped[k + 1]);
    firmware::ProgramFlow flow;
    EXPECT_FALSE(RunCycle(flow, swapped).in_order) << "swapped " << k;
  }
  // Two cycles' checkpoints run together into one (a skipped kick point).
  std::vector<Checkpoint> doubled = InOrder();
  for (Checkpoint c : InOrder()) doubled.push_back(c);
  firmware::ProgramFlow flow;
  EXPECT_FALSE(RunCycle(flow, doubled).in_order);
  firmware::ProgramFlow empty;
  EXPECT_FALSE(RunCycle(empty, {}).in_order);
}

TEST(ProgramFlow, FailureIsLatchedButEachCycleIsJudgedAfresh) {
  firmware::ProgramFlow flow;
  std::vector<Checkpoint> seq = InOrder();
  seq.pop_back();
  EXPECT_FALSE(RunCycle(flow, seq).in_order);
  // The next cycle's record is clean again (its own verdict is in order),
  // but the flow stays failed: the loop never kicks again.
  EXPECT_TRUE(RunCycle(flow, InOrder()).in_order);
  EXPECT_TRUE(flow.failed());
}

TEST(ProgramFlow, CheckpointsHaveNames) {
  for (std::uint32_t i = 0; i < kCheckpointCount; ++i) {
    EXPECT_STRNE(firmware::CheckpointName(static_cast<Checkpoint>(i)), "unknown") << i;
  }
  EXPECT_STREQ(firmware::CheckpointName(static_cast<Checkpoint>(kCheckpointCount)), "unknown");
}

}  // namespace
