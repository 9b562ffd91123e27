// The station's follower of a board's console file: whole TLM lines only,
// the console's other lines skipped, bad ones counted, a file that starts
// again followed from its start.
#include "tools/station/tlm_follow.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/cycle/telemetry_codec.hpp"

namespace {

using tools::station::Telemetry;
using tools::station::TlmFollower;

std::string TlmLine(std::uint32_t cycle) {
  core::TelemetryRecord r{};
  r.cycle = cycle;
  r.command = {250, 0, 0, -100, false};
  std::uint8_t bytes[core::kTelemetryBytes];
  char hex[2 * core::kTelemetryBytes + 1];
  core::EncodeTelemetry(r, bytes);
  core::TelemetryToHex(bytes, hex);
  return std::string("TLM ") + hex + "\r\n";
}

void Append(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::app) << text;
}

TEST(StationTlmFollow, ReadsWholeTlmLinesAsTheFileGrows) {
  const std::string path = ::testing::TempDir() + "/station_tlm_follow_console.log";
  std::filesystem::remove(path);
  TlmFollower follower(path);
  EXPECT_TRUE(follower.Poll().empty()) << "no file yet";

  const std::string first = TlmLine(7);
  Append(path, "BOOT stickslip\r\nRXF 3 00ff\r\n" + first.substr(0, 100));
  EXPECT_TRUE(follower.Poll().empty()) << "half a line is not a record";
  Append(path, first.substr(100) + TlmLine(8) + "TLM 00\r\n" + std::string(5000, 'x') + "\n" + TlmLine(9));
  const std::vector<Telemetry> got = follower.Poll();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].record.cycle, 7u);
  EXPECT_EQ(got[0].record.command.reach, 250);
  EXPECT_EQ(got[0].record.command.curl, -100);
  EXPECT_EQ(got[2].record.cycle, 9u);
  EXPECT_EQ(follower.records(), 3u);
  EXPECT_EQ(follower.refused(), 2u) << "the short TLM line and the overlong line";
  EXPECT_TRUE(follower.Poll().empty()) << "nothing new";

  std::ofstream(path, std::ios::binary | std::ios::trunc) << TlmLine(1);  // a new run
  const std::vector<Telemetry> again = follower.Poll();
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].record.cycle, 1u);
  std::filesystem::remove(path);
}

}  // namespace
