// The plant's injected faults (hal/common/plant_model.hpp) and their place
// in the run script's header, bytes 57..63 (hal/common/run_script.hpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core/fixed/angle.hpp"
#include "core/tables/image_format.hpp"
#include "hal/common/plant_model.hpp"
#include "hal/common/run_script.hpp"

namespace {

using hal::PlantFaultKind;

// A valid one-cycle script whose header bytes 57..63 are `fault`.
std::vector<std::uint8_t> Script(const std::uint8_t (&fault)[7]) {
  std::vector<std::uint8_t> s(hal::kRunScriptHeaderBytes + hal::kRunScriptCommandBytes, 0);
  core::image::WriteU32(&s[0], hal::kRunScriptMagic);
  core::image::WriteU16(&s[4], hal::kRunScriptVersion);
  core::image::WriteU32(&s[8], 1);
  core::image::WriteU32(&s[12], 10000);
  core::image::WriteU32(&s[32], 50000);
  core::image::WriteI32(&s[36], 4096);
  core::image::WriteU32(&s[44], 1);
  core::image::WriteU32(&s[64], 0x53544E31u);  // the operator station
  for (int i = 0; i < 7; ++i) s[57 + static_cast<std::size_t>(i)] = fault[i];
  return s;
}

TEST(RunScriptPlantFault, NoFaultIsAllZero) {
  hal::RunScript rs;
  const auto s = Script({0, 0, 0, 0, 0, 0, 0});
  ASSERT_EQ(rs.Load(s.data(), s.size()), core::Status::kOk) << rs.error();
  EXPECT_EQ(rs.settings().plant.fault.kind, PlantFaultKind::kNone);
}

TEST(RunScriptPlantFault, KindJointCycleAndMagnitudeRoundTrip) {
  hal::RunScript rs;
  // Drift on the stick (2) from cycle 0x030201, -2 units of 256 counts per cycle.
  const auto s = Script({0x23, 0x01, 0x02, 0x03, 0xFE, 0xFF, 0xFF});
  ASSERT_EQ(rs.Load(s.data(), s.size()), core::Status::kOk) << rs.error();
  const hal::PlantFault& f = rs.settings().plant.fault;
  EXPECT_EQ(f.kind, PlantFaultKind::kEncoderDrift);
  EXPECT_EQ(f.joint, core::kStick);
  EXPECT_EQ(f.from_cycle, 0x030201u);
  EXPECT_EQ(f.magnitude, -512);
  // The i24 extremes cover the whole int32 range in steps of 256.
  const auto top = Script({0x31, 0, 0, 0, 0xFF, 0xFF, 0x7F});
  ASSERT_EQ(rs.Load(top.data(), top.size()), core::Status::kOk) << rs.error();
  EXPECT_EQ(rs.settings().plant.fault.kind, PlantFaultKind::kEncoderJump);
  EXPECT_EQ(rs.settings().plant.fault.magnitude, 0x7FFFFF00);
  const auto bottom = Script({0x01, 0, 0, 0, 0x00, 0x00, 0x80});
  ASSERT_EQ(rs.Load(bottom.data(), bottom.size()), core::Status::kOk) << rs.error();
  EXPECT_EQ(rs.settings().plant.fault.magnitude, std::int32_t{-0x7FFFFFFF} - 1);
}

TEST(RunScriptPlantFault, UnknownKindsAndStrayBytesAreRefused) {
  const std::uint8_t bad[][7] = {
      {0x05, 0, 0, 0, 0, 0, 0},  // kind 5
      {0x0F, 0, 0, 0, 0, 0, 0},  // kind 15
      {0x42, 0, 0, 0, 0, 0, 0},  // bit 6
      {0x82, 0, 0, 0, 0, 0, 0},  // bit 7
      {0x10, 0, 0, 0, 0, 0, 0},  // a joint without a fault
      {0x00, 1, 0, 0, 0, 0, 0},  // a cycle without a fault
      {0x00, 0, 0, 0, 0, 0, 1},  // a magnitude without a fault
  };
  for (const auto& b : bad) {
    hal::RunScript rs;
    const auto s = Script(b);
    EXPECT_EQ(rs.Load(s.data(), s.size()), core::Status::kOutOfRange) << "byte 57 = " << int{b[0]};
    EXPECT_NE(std::string(rs.error()).find("57"), std::string::npos) << rs.error();
  }
}

core::ExcavatorParams Params() {
  core::ExcavatorParams p{};
  for (auto& r : p.joint_rate_max_per_s) r = core::AngleFromMillidegrees(30000);
  return p;
}

hal::PlantConfig Config(PlantFaultKind kind, std::int32_t magnitude = 0) {
  hal::PlantConfig c{};
  c.lag_time_constant_us = 50000;
  c.encoder_lsb = 1;
  c.fault = {kind, core::kBoom, 3, magnitude};
  return c;
}

core::JointAngles Target() {
  core::JointAngles q{};
  for (auto& a : q.q) a = core::AngleFromMillidegrees(10000);
  return q;
}

// Runs cycles 0..5 towards Target() and returns each cycle's boom reading and
// the true boom angle.
struct Trace {
  std::int32_t read[6];
  std::int32_t actual[6];
  std::int32_t other_read[6];  // the stick: never faulty
};

Trace RunPlant(const hal::PlantConfig& config) {
  hal::PlantModel plant;
  plant.Init(Params(), config, core::JointAngles{});
  Trace t{};
  for (std::uint32_t c = 0; c < 6; ++c) {
    if (c > 0) plant.Step(Target(), true, 10000, c);
    const core::JointAngles m = plant.Measure(c);
    t.read[c] = m.q[core::kBoom].raw;
    t.actual[c] = plant.actual().q[core::kBoom].raw;
    t.other_read[c] = m.q[core::kStick].raw;
  }
  return t;
}

TEST(PlantFault, EachKindActsFromItsCycleOnOneJoint) {
  const Trace healthy = RunPlant(Config(PlantFaultKind::kNone));
  for (int c = 1; c < 6; ++c) ASSERT_GT(healthy.actual[c], healthy.actual[c - 1]);

  const Trace jump = RunPlant(Config(PlantFaultKind::kEncoderJump, 1000));
  const Trace stuck = RunPlant(Config(PlantFaultKind::kEncoderStuck));
  const Trace drift = RunPlant(Config(PlantFaultKind::kEncoderDrift, 1000));
  const Trace seized = RunPlant(Config(PlantFaultKind::kJointSeized));
  for (int c = 0; c < 6; ++c) {
    const bool on = c >= 3;
    EXPECT_EQ(jump.read[c], healthy.read[c] + (on ? 1000 : 0)) << c;
    EXPECT_EQ(stuck.read[c], on ? healthy.read[2] : healthy.read[c]) << c;
    EXPECT_EQ(drift.read[c], healthy.read[c] + (on ? 1000 * (c - 2) : 0)) << c;
    EXPECT_EQ(seized.actual[c], on ? healthy.actual[2] : healthy.actual[c]) << c;
    EXPECT_EQ(seized.read[c], seized.actual[c]) << c;  // its encoder still reads it
    // The true motion is the healthy one unless the joint seized, and no
    // other joint is touched.
    EXPECT_EQ(jump.actual[c], healthy.actual[c]);
    EXPECT_EQ(stuck.actual[c], healthy.actual[c]);
    for (const Trace* t : {&jump, &stuck, &drift, &seized}) EXPECT_EQ(t->other_read[c], healthy.other_read[c]);
  }
}

TEST(PlantFault, NoiseIsTheHealthyPlantsWhateverTheFault) {
  hal::PlantConfig a = Config(PlantFaultKind::kNone);
  a.noise_amplitude = 5000;
  a.noise_seed = 9;
  hal::PlantConfig b = a;
  b.fault = {PlantFaultKind::kEncoderStuck, core::kSwing, 0, 0};
  const Trace ta = RunPlant(a), tb = RunPlant(b);
  for (int c = 0; c < 6; ++c) EXPECT_EQ(ta.other_read[c], tb.other_read[c]);
}

}  // namespace
