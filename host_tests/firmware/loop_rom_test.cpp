// The periodic ROM test in the firmware's own loop (firmware::RunController
// on the host HAL, as the simulator runs it): a bit of the table image
// flipped mid-run is reported within the bound the loop states at boot, the
// machine is held from that cycle on, and an untouched image runs clean.
// The boards run the same test in QEMU (fw_<board>_rom_test_detects_flipped_bit).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/cycle/cycle_types.hpp"
#include "core/tables/image_scrub.hpp"
#include "firmware/controller_loop.hpp"
#include "firmware/diagnostics.hpp"
#include "hal/hal.hpp"
#include "hal/host/host_backend.hpp"
#include "tools/common/atomic_file.hpp"

namespace {

struct LoopRun {
  std::vector<core::TelemetryRecord> tlm;
  std::vector<std::string> log;
  int exit_code = -1;
};

constexpr std::uint32_t kNoFlip = 0xFFFFFFFFu;

// The firmware test data's demo (stickslip-fw-testdata): 169,120 bytes,
// 365 cycles. Flips bit 4 of `byte` after cycle `flip_after`, from the
// telemetry hook, i.e. between two cycles.
LoopRun RunDemo(std::uint32_t flip_after, std::size_t byte) {
  LoopRun r;
  hal::host::HostRun run;
  run.table_image = tools::ReadBinaryFile(STICKSLIP_FW_DATA_DIR "/demo.img");
  run.run_script = tools::ReadBinaryFile(STICKSLIP_FW_DATA_DIR "/demo.run");
  run.on_cycle = [&r, flip_after, byte](const core::TelemetryRecord& record, const core::JointAngles&) {
    r.tlm.push_back(record);
    if (record.cycle != flip_after) return;
    std::size_t bytes = 0;
    // The host keeps the image in writable memory, as QEMU's flash is.
    auto* image = const_cast<std::uint8_t*>(hal::TableImage(bytes));
    ASSERT_LT(byte, bytes);
    image[byte] = static_cast<std::uint8_t>(image[byte] ^ 0x10u);
  };
  run.on_log = [&r](const std::string& line) { r.log.push_back(line); };
  EXPECT_EQ(hal::host::Configure(run), core::Status::kOk) << hal::host::ConfigureError();
  r.exit_code = firmware::RunController();
  return r;
}

bool Logged(const LoopRun& r, const std::string& text) {
  for (const std::string& line : r.log) {
    if (line.find(text) != std::string::npos) return true;
  }
  return false;
}

// The first cycle whose telemetry carries kTablesInvalid, or kNoFlip.
std::uint32_t FirstTablesFault(const LoopRun& r) {
  for (const core::TelemetryRecord& t : r.tlm) {
    if (t.fault == core::FaultCode::kTablesInvalid) return t.cycle;
  }
  return kNoFlip;
}

TEST(LoopRomTest, UntouchedImageRunsClean) {
  const LoopRun r = RunDemo(kNoFlip, 0);
  ASSERT_EQ(r.tlm.size(), 365u);
  EXPECT_TRUE(Logged(r,
                     "rom test: 224832 bytes in slices of 2048, a pass every 110 cycles; "
                     "a flipped bit is reported within 220 cycles"));
  EXPECT_FALSE(Logged(r, "CORRUPTED"));
  EXPECT_EQ(FirstTablesFault(r), kNoFlip);
  EXPECT_EQ(r.exit_code, 0);
}

TEST(LoopRomTest, FlipBehindTheScanIsReportedByTheNextPass) {
  // Slice 17 (bytes 34,816..36,863) was checked at cycle 17, and cycle 100
  // is past it; a flip there is only seen when the next pass ends, at cycle
  // 2 x 110 - 1 = 219.
  const LoopRun r = RunDemo(100, 17 * 2048 + 1024);
  EXPECT_TRUE(Logged(r, "TABLES CORRUPTED at run time")) << "no report";
  EXPECT_TRUE(Logged(r, "(cycle 219, after 1 good passes)"));
  const std::uint32_t found = FirstTablesFault(r);
  ASSERT_NE(found, kNoFlip);
  EXPECT_EQ(found, 219u);
  EXPECT_LE(found - 100, core::ImageScrubDetectionBoundCycles(224832));
  for (const core::TelemetryRecord& t : r.tlm) {
    if (t.cycle < found) continue;
    EXPECT_EQ(t.fault, core::FaultCode::kTablesInvalid) << "cycle " << t.cycle;
    EXPECT_EQ(t.status, core::CycleStatus::kSafeState) << "cycle " << t.cycle;
  }
  EXPECT_EQ(r.exit_code, 1);
}

TEST(LoopRomTest, FlipAheadOfTheScanIsReportedByThePassUnderWay) {
  // Cycle 20: the first pass has not reached byte 150,000 (slice 73) yet.
  const LoopRun r = RunDemo(20, 150000);
  EXPECT_EQ(FirstTablesFault(r), 109u);
  EXPECT_TRUE(Logged(r, "(cycle 109, after 0 good passes)"));
}

TEST(LoopRomTest, FlipInTheHeaderIsReported) {
  const LoopRun r = RunDemo(200, 17);  // the machine id, checked at boot only
  const std::uint32_t found = FirstTablesFault(r);
  ASSERT_NE(found, kNoFlip);
  EXPECT_GT(found, 200u);
  EXPECT_LE(found - 200, core::ImageScrubDetectionBoundCycles(224832));
}

}  // namespace

namespace {

TEST(LoopRomTest, CorruptionOverridesAFaultTheOperatorCouldAcknowledge) {
  std::vector<std::uint8_t> img(4096, 0x5A);
  core::ImageScrubState scrub{};
  core::StartImageScrub(scrub, img.data(), static_cast<std::uint32_t>(img.size()), 0x12345678u);  // not its CRC
  core::ControllerState state{};
  core::LatchFault(state, core::FaultCode::kOperatorFault);
  for (int slice = 0; slice < 4; ++slice) firmware::RunRomTestSlice(scrub, state);
  EXPECT_EQ(scrub.status, core::ImageScrubStatus::kCorrupted);
  EXPECT_EQ(state.latched_fault, core::FaultCode::kTablesInvalid);
  EXPECT_EQ(state.status, core::CycleStatus::kSafeState);
}

}  // namespace

namespace {

// The host runs the loop many times in one process (sweeps, tests). A run
// whose tables are refused must not scrub the previous run's image, which the
// host HAL has freed by then (ASan: heap-use-after-free before the fix).
TEST(LoopRomTest, ARunWithRefusedTablesDoesNotScrubThePreviousImage) {
  const LoopRun good = RunDemo(kNoFlip, 0);
  ASSERT_EQ(good.exit_code, 0);

  LoopRun bad;
  hal::host::HostRun run;
  run.table_image = tools::ReadBinaryFile(STICKSLIP_FW_DATA_DIR "/demo.img");
  run.table_image.resize(run.table_image.size() / 2);  // truncated: refused at boot
  run.run_script = tools::ReadBinaryFile(STICKSLIP_FW_DATA_DIR "/demo.run");
  run.on_cycle = [&bad](const core::TelemetryRecord& record, const core::JointAngles&) { bad.tlm.push_back(record); };
  run.on_log = [&bad](const std::string& line) { bad.log.push_back(line); };
  ASSERT_EQ(hal::host::Configure(run), core::Status::kOk) << hal::host::ConfigureError();
  bad.exit_code = firmware::RunController();
  EXPECT_TRUE(Logged(bad, "TABLES REJECTED"));
  EXPECT_FALSE(Logged(bad, "CORRUPTED"));  // no scrub of a stale image
  ASSERT_FALSE(bad.tlm.empty());
  for (const core::TelemetryRecord& t : bad.tlm) EXPECT_EQ(t.fault, core::FaultCode::kTablesInvalid);
  EXPECT_EQ(bad.exit_code, 1);
}

}  // namespace
