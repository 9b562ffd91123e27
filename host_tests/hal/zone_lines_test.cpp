// The OUT and INC lines (hal/common/zone_lines.hpp): every field in its
// place, and the longest entry a run can produce fits the line whole.
#include "hal/common/zone_lines.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace {

TEST(ZoneLines, TheWarningOutputLineNamesTheZoneAndTheLamp) {
  EXPECT_EQ(std::string(hal::WarningOutputLine(core::Zone::kWarning, 1).c_str()), "OUT zone=warning lamp=1");
  EXPECT_EQ(hal::WarningLampBits(core::Zone::kClear), 0u);
  EXPECT_EQ(hal::WarningLampBits(core::Zone::kWarning), 1u);
  EXPECT_EQ(hal::WarningLampBits(core::Zone::kStop), 2u);
  EXPECT_EQ(hal::WarningLampBits(core::Zone::kUnknown), 3u);
}

TEST(ZoneLines, AnIncursionLineHasEveryField) {
  core::IncursionEntry e{};
  e.sequence = 3;
  e.link = 4;
  e.zone = core::Zone::kStop;
  e.start_cycle = 120;
  e.start_time_us = 1200000;
  e.duration_us = 250000;
  e.cycles = 25;
  e.min_clearance_um = -42;
  e.min_cycle = 130;
  e.min_outcome = core::FilterOutcome::kSlid;
  e.outcomes = 0x0009;
  e.end = core::IncursionEnd::kClear;
  EXPECT_EQ(std::string(hal::IncursionLine(e, 7).c_str()),
            "INC seq=3 link=4 zone=stop cycle=120 t_us=1200000 dur_us=250000 cycles=25 min_um=-42 at=130 "
            "outcome=slid seen=9 open=0 lost=7");
}

TEST(ZoneLines, TheLongestEntryOfAnyRunFitsWhole) {
  // A script holds at most 10^7 cycles of at most 1 s; every number at its widest.
  core::IncursionEntry e{};
  e.sequence = 80000000;
  e.link = 7;
  e.zone = core::Zone::kWarning;
  e.start_cycle = 10000000;
  e.start_time_us = 10000000000000ull;
  e.duration_us = 10000000000000ull;
  e.cycles = 10000000;
  e.min_clearance_um = INT32_MIN;
  e.min_cycle = 10000000;
  e.min_outcome = core::FilterOutcome::kRecheckFailed;
  e.outcomes = 0xFFFF;
  e.end = core::IncursionEnd::kRunEnd;
  const std::string line = hal::IncursionLine(e, 80000000).c_str();
  EXPECT_LE(line.size(), 195u);
  EXPECT_TRUE(line.ends_with(" open=1 lost=80000000")) << line;
}

}  // namespace
