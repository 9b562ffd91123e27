// The sensor plausibility checks in closed loop: the firmware's own loop
// against the simulated plant with one injected fault (hal/common/
// plant_model.hpp), on the synthetic corner-stencil tables. Each fault
// latches kSensorFault within its documented number of cycles
// (docs/reliability.md, "Sensor plausibility"); noisy, slow, erring digs
// without a fault never do.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "hal/common/run_script.hpp"
#include "test_tables.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"

namespace {

constexpr double kInjectAtS = 3.0;  // in phase b: reach out and down, boom and stick moving
constexpr std::uint32_t kInjectAtCycle = 300;

const test_support::TestTables& CornerTables() {
  static const auto t =
      test_support::MakeTables(test_support::TestContents({}, test_support::CornerStencil(8.0, -1.8, 4.0)));
  return t;
}

tools::sim::Scenario CornerScenario() { return tools::sim::LoadScenario(STICKSLIP_SIM_TEST_DATA "/corner_test.json"); }

tools::sim::RunResult RunDig(const tools::sim::Scenario& s, std::uint64_t seed = 1) {
  tools::sim::RunInputs in;
  in.image = CornerTables().Bytes();
  in.script = tools::sim::CompileRunScript(s, test_support::kTestMachineId, 0, seed);
  in.scenario_name = s.name;
  in.period_s = s.period_s;
  return tools::sim::RunSimulation(in);
}

// The first cycle whose telemetry reports a fault, and that fault.
struct FirstFault {
  std::uint32_t cycle;
  core::FaultCode fault;
};

std::optional<FirstFault> FindFirstFault(const tools::sim::RunResult& r) {
  for (const auto& s : r.trace.samples) {
    if (s.telemetry.fault != core::FaultCode::kNone) return FirstFault{s.telemetry.cycle, s.telemetry.fault};
  }
  return std::nullopt;
}

tools::sim::Scenario WithFault(hal::PlantFaultKind kind, core::Joint joint, double magnitude_deg = 0) {
  tools::sim::Scenario s = CornerScenario();
  s.plant.fault = kind;
  s.plant.fault_joint = static_cast<int>(joint);
  s.plant.fault_from_s = kInjectAtS;
  s.plant.fault_magnitude_deg = magnitude_deg;
  return s;
}

// Latches kSensorFault no earlier than the injection and within `cycles` of it.
void ExpectLatchedWithin(const tools::sim::Scenario& s, std::uint32_t cycles) {
  const tools::sim::RunResult r = RunDig(s);
  ASSERT_TRUE(r.tables_valid) << r.tables_error;
  const auto first = FindFirstFault(r);
  ASSERT_TRUE(first.has_value()) << "no fault latched";
  EXPECT_EQ(first->fault, core::FaultCode::kSensorFault);
  EXPECT_GE(first->cycle, kInjectAtCycle);
  EXPECT_LE(first->cycle, kInjectAtCycle + cycles) << "latched " << first->cycle - kInjectAtCycle << " cycles late";
  // Latched: the rest of the run holds in the safe state.
  EXPECT_EQ(r.trace.samples.back().telemetry.fault, core::FaultCode::kSensorFault);
  EXPECT_EQ(r.trace.samples.back().telemetry.status, core::CycleStatus::kSafeState);
}

TEST(SensorFaultClosedLoop, AnEncoderJumpLatchesInTheCycleItHappens) {
  // 1° in one cycle: above the stick's 40°/s x 10 ms x 1.25 + 2N = 0.51°.
  ExpectLatchedWithin(WithFault(hal::PlantFaultKind::kEncoderJump, core::kStick, 1.0), 0);
  ExpectLatchedWithin(WithFault(hal::PlantFaultKind::kEncoderJump, core::kBoom, -1.0), 0);
}

TEST(SensorFaultClosedLoop, ASmallEncoderJumpAwayFromTheSetpointIsATrackingError) {
  // 0.2°: below every rate limit, but far more than 2N + margin (0.03°).
  ExpectLatchedWithin(WithFault(hal::PlantFaultKind::kEncoderJump, core::kSwing, 0.2), 0);
}

TEST(SensorFaultClosedLoop, AStuckEncoderLatchesOnceTheSetpointMovesAway) {
  ExpectLatchedWithin(WithFault(hal::PlantFaultKind::kEncoderStuck, core::kBoom), 20);
  ExpectLatchedWithin(WithFault(hal::PlantFaultKind::kEncoderStuck, core::kStick), 20);
}

TEST(SensorFaultClosedLoop, ASeizedJointLatches) {
  ExpectLatchedWithin(WithFault(hal::PlantFaultKind::kJointSeized, core::kBoom), 20);
  ExpectLatchedWithin(WithFault(hal::PlantFaultKind::kJointSeized, core::kStick), 20);
  // Its encoder still reads it, noise and all: the noise cannot fake progress.
  auto noisy = WithFault(hal::PlantFaultKind::kJointSeized, core::kBoom);
  noisy.plant.noise_deg = 0.004;
  ExpectLatchedWithin(noisy, 20);
}

TEST(SensorFaultClosedLoop, AFastDriftingEncoderIsATrackingError) {
  // 5°/s = 0.05° per cycle: below the rate limits; the plant cannot follow
  // a reading that runs away from its setpoint faster than 2N + margin.
  ExpectLatchedWithin(WithFault(hal::PlantFaultKind::kEncoderDrift, core::kSwing, 5.0), 1);
  ExpectLatchedWithin(WithFault(hal::PlantFaultKind::kEncoderDrift, core::kSwing, -5.0), 1);
}

TEST(SensorFaultClosedLoop, TheSameFaultGivesTheSameTelemetry) {
  const auto s = WithFault(hal::PlantFaultKind::kEncoderStuck, core::kBoom);
  tools::sim::RunInputs in;
  in.image = CornerTables().Bytes();
  in.script = tools::sim::CompileRunScript(s, test_support::kTestMachineId, 0, 1);
  in.collect_tlm = true;
  const auto a = tools::sim::RunSimulation(in);
  const auto b = tools::sim::RunSimulation(in);
  EXPECT_EQ(a.tlm_lines, b.tlm_lines);
  in.script = tools::sim::CompileRunScript(CornerScenario(), test_support::kTestMachineId, 0, 1);
  EXPECT_NE(a.tlm_lines, tools::sim::RunSimulation(in).tlm_lines);  // the fault changed the run
}

// No false positive: operator error up to ±30° / ±50%, sensor noise close
// to the default bound, plants up to twice the reference lag.
TEST(SensorFaultClosedLoop, NoisySlowErringDigsNeverLatch) {
  for (const double lag_s : {0.05, 0.1}) {
    tools::sim::Scenario s = CornerScenario();
    s.plant.noise_deg = 0.004;  // + one 20-bit step < the 0.005° default
    s.plant.lag_s = lag_s;
    s.error.direction_deg = 30;
    s.error.magnitude = 0.5;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      s.plant.noise_seed = static_cast<std::uint32_t>(seed + 10);
      const auto r = RunDig(s, seed);
      ASSERT_TRUE(r.tables_valid) << r.tables_error;
      const auto first = FindFirstFault(r);
      EXPECT_FALSE(first.has_value()) << "lag " << lag_s << " s, seed " << seed << ": "
                                      << core::FaultCodeName(first->fault) << " at cycle " << first->cycle;
    }
  }
}

// A plant as slow as the lag bound (200 ms): with ±30° / ±50% operator
// error it lags so far that the clearance monitor latches kClearanceLost
// late in some digs (the measured machine is where the setpoint was long
// ago); until then, and in the digs it does not, no sensor check trips.
TEST(SensorFaultClosedLoop, APlantAtTheLagBoundNeverLatchesASensorFault) {
  tools::sim::Scenario s = CornerScenario();
  s.plant.noise_deg = 0.004;
  s.plant.lag_s = 0.2;
  s.error.direction_deg = 30;
  s.error.magnitude = 0.5;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    s.plant.noise_seed = static_cast<std::uint32_t>(seed + 10);
    const auto r = RunDig(s, seed);
    ASSERT_TRUE(r.tables_valid) << r.tables_error;
    const auto first = FindFirstFault(r);
    const std::uint32_t checked = first ? first->cycle : static_cast<std::uint32_t>(r.trace.samples.size());
    EXPECT_GT(checked, 1300u) << "seed " << seed;  // phases a and b, and most of c, were checked
    if (first) {
      EXPECT_NE(first->fault, core::FaultCode::kSensorFault) << "seed " << seed << " at cycle " << first->cycle;
    }
  }
}

// A plant noisier and slower than the defaults: the run script's own figures
// widen the bounds (hal::ApplyRunSettings), so the checks stay quiet.
TEST(SensorFaultClosedLoop, ANoisierSlowerPlantWidensTheBoundsInsteadOfTripping) {
  tools::sim::Scenario s = CornerScenario();
  s.plant.noise_deg = 0.05;
  s.plant.lag_s = 0.5;
  const auto r = RunDig(s);
  ASSERT_TRUE(r.tables_valid) << r.tables_error;
  const auto first = FindFirstFault(r);
  EXPECT_FALSE(first.has_value()) << core::FaultCodeName(first->fault) << " at cycle " << first->cycle;
}

// The scenario's "plant": {"fault": ...} reaches the run script's bytes 57..63.
std::string WriteScenario(const std::string& name, const std::string& fault_json) {
  std::string text;
  std::ifstream in(STICKSLIP_SIM_TEST_DATA "/corner_test.json");
  text.assign(std::istreambuf_iterator<char>(in), {});
  const std::string key = "\"noise_seed\": 3";
  const auto at = text.find(key);
  EXPECT_NE(at, std::string::npos);
  text.insert(at + key.size(), ", \"fault\": " + fault_json);
  const auto path = std::filesystem::temp_directory_path() / ("stickslip-sensor-" + name + ".json");
  std::ofstream(path) << text;
  return path.string();
}

TEST(SensorFaultScenario, TheFaultTravelsInTheRunScript) {
  const auto path =
      WriteScenario("drift", R"({"kind": "encoder_drift", "joint": "stick", "from_s": 2.5, "drift_deg_per_s": -4.5})");
  const tools::sim::Scenario s = tools::sim::LoadScenario(path);
  EXPECT_EQ(s.plant.fault, hal::PlantFaultKind::kEncoderDrift);
  const auto script = tools::sim::CompileRunScript(s, test_support::kTestMachineId, 0);
  hal::RunScript rs;
  ASSERT_EQ(rs.Load(script.bytes.data(), script.bytes.size()), core::Status::kOk) << rs.error();
  const hal::PlantFault& f = rs.settings().plant.fault;
  EXPECT_EQ(f.kind, hal::PlantFaultKind::kEncoderDrift);
  EXPECT_EQ(f.joint, core::kStick);
  EXPECT_EQ(f.from_cycle, 250u);
  // -4.5°/s x 10 ms = -0.045° per cycle, to 256 counts.
  EXPECT_NEAR(f.magnitude, -0.045 / 360.0 * 4294967296.0, 128);
  EXPECT_EQ(f.magnitude % 256, 0);
  std::filesystem::remove(path);
}

TEST(SensorFaultScenario, BadFaultsSayWhatAndWhere) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"kind": "encoder_melted", "joint": "boom", "from_s": 1})", "plant.fault.kind"},
      {R"({"kind": "encoder_stuck", "joint": "elbow", "from_s": 1})", "plant.fault.joint"},
      {R"({"kind": "encoder_jump", "joint": "boom", "from_s": 1})", "plant.fault.jump_deg"},
      {R"({"kind": "encoder_stuck", "joint": "boom", "from_s": 1, "jump_deg": 1})", "plant.fault.jump_deg"},
      {R"({"kind": "encoder_drift", "joint": "boom", "from_s": 1})", "plant.fault.drift_deg_per_s"},
      {R"({"kind": "encoder_jump", "joint": "boom", "from_s": 1, "jump_deg": 400})", "plant.fault.jump_deg"},
      {R"({"kind": "joint_seized", "joint": "boom", "from_s": -1})", "plant.fault.from_s"},
      {R"({"kind": "joint_seized", "joint": "boom"})", "plant.fault.from_s"},
      {R"({"kind": "joint_seized", "joint": "boom", "from_s": 1, "when": 2})", "when"},
  };
  int i = 0;
  for (const auto& [json, where] : cases) {
    const auto path = WriteScenario("bad" + std::to_string(i++), json);
    try {
      tools::sim::LoadScenario(path);
      ADD_FAILURE() << json << " was accepted";
    } catch (const tools::ToolError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(where), std::string::npos) << json << " -> " << what;
    }
    std::filesystem::remove(path);
  }
}

}  // namespace
