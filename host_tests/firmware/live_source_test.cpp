// A live run script (operator source byte 76 = 1) on the host HAL: refused
// without an operator transport, and with one the frames come from the
// transport alone, never from the script's own station. The firmware test
// data's demo script and tables.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/link/link_frame.hpp"
#include "firmware/controller_loop.hpp"
#include "hal/host/host_backend.hpp"
#include "tools/common/atomic_file.hpp"

namespace {

std::vector<std::uint8_t> LiveDemoScript() {
  std::vector<std::uint8_t> script = tools::ReadBinaryFile(STICKSLIP_FW_DATA_DIR "/demo.run");
  script.at(76) = 1;
  return script;
}

// Sends one good frame from the script's station in each of the cycles
// [first, last), and counts the return frames it is given.
class CountingTransport final : public hal::host::OperatorTransport {
 public:
  CountingTransport(std::uint32_t station, std::uint32_t machine, std::uint32_t first, std::uint32_t last)
      : station_(station), machine_(machine), first_(first), last_(last) {}

  core::Status Receive(std::uint32_t cycle, std::uint64_t now_us,
                       std::uint8_t (&buffer)[core::link::kReceiveBufferBytes], std::size_t& size) override {
    size = 0;
    if (cycle < first_ || cycle >= last_ || cycle == served_) return core::Status::kUnavailable;
    served_ = cycle;
    core::link::CommandFrame f{};
    f.command.acknowledge = true;  // at neutral: clears the boot's link timeout
    f.sequence = cycle;
    f.source_id = station_;
    f.destination_id = machine_;
    f.timestamp_us = now_us;
    std::uint8_t bytes[core::link::kCommandFrameBytes];
    core::link::EncodeCommandFrame(f, bytes);
    for (std::size_t i = 0; i < sizeof(bytes); ++i) buffer[i] = bytes[i];
    size = sizeof(bytes);
    return core::Status::kOk;
  }
  core::Status Send(std::uint32_t, const std::uint8_t (&)[core::link::kReturnFrameBytes]) override {
    ++returns;
    return core::Status::kOk;
  }
  std::uint32_t returns = 0;

 private:
  std::uint32_t station_, machine_, first_, last_;
  std::uint32_t served_ = 0xFFFFFFFFu;
};

TEST(LiveSource, IsRefusedWithoutATransport) {
  hal::host::HostRun run;
  run.table_image = tools::ReadBinaryFile(STICKSLIP_FW_DATA_DIR "/demo.img");
  run.run_script = LiveDemoScript();
  EXPECT_EQ(hal::host::Configure(run), core::Status::kFailedPrecondition);
  const std::string error = hal::host::ConfigureError();
  EXPECT_NE(error.find("operator source (byte 76) is 1"), std::string::npos) << error;
  EXPECT_NE(error.find("no operator transport"), std::string::npos) << error;
}

TEST(LiveSource, TakesItsFramesFromTheTransportAlone) {
  hal::host::HostRun run;
  run.table_image = tools::ReadBinaryFile(STICKSLIP_FW_DATA_DIR "/demo.img");
  run.run_script = LiveDemoScript();
  std::vector<core::TelemetryRecord> tlm;
  run.on_cycle = [&tlm](const core::TelemetryRecord& r, const core::JointAngles&) { tlm.push_back(r); };
  // Configure first to learn the station and machine the script names.
  CountingTransport probe(0, 0, 0, 0);
  run.operator_transport = &probe;
  ASSERT_EQ(hal::host::Configure(run), core::Status::kOk) << hal::host::ConfigureError();
  const std::uint32_t station = hal::host::Machine().script().settings().link.station_id;
  const std::vector<std::uint8_t> id_text = tools::ReadBinaryFile(STICKSLIP_FW_DATA_DIR "/demo.machine_id");
  const auto machine = static_cast<std::uint32_t>(std::stoul(std::string(id_text.begin(), id_text.end()), nullptr, 16));
  CountingTransport live(station, machine, 50, 100);
  run.operator_transport = &live;
  ASSERT_EQ(hal::host::Configure(run), core::Status::kOk) << hal::host::ConfigureError();
  static_cast<void>(firmware::RunController());
  ASSERT_GT(tlm.size(), 130u);
  // Before cycle 50 no frame: the script's station, which would have sent
  // one every cycle, stays silent in a live run.
  EXPECT_EQ(tlm[49].link.counters.good, 0u);
  EXPECT_EQ(tlm[49].link.state, core::link::LinkState::kTimedOut);
  EXPECT_EQ(tlm[99].link.counters.good, 50u);
  EXPECT_EQ(tlm[99].link.state, core::link::LinkState::kOk);
  EXPECT_EQ(tlm.back().link.counters.good, 50u);  // and none after the transport stops
  EXPECT_EQ(live.returns, tlm.size());
}

}  // namespace
