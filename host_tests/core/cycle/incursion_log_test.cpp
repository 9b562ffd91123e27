// The incursion log (core/cycle/incursion_log.hpp): entries open when a link
// leaves the clear zone and finish when it is back, with the right duration,
// minimum clearance, most severe zone and outcomes; the ring wraps, keeps the
// newest entries and counts what it overwrote.
#include "core/cycle/incursion_log.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

constexpr std::int32_t kK = 100000;
constexpr std::int32_t kBand = 200000;
constexpr std::uint64_t kPeriodUs = 10000;

// One cycle's record with the given clearances (the rest clear).
core::TelemetryRecord Cycle(std::uint32_t cycle, std::vector<std::pair<std::uint32_t, std::int32_t>> clearances,
                            core::FilterOutcome outcome = core::FilterOutcome::kFree) {
  core::TelemetryRecord r{};
  r.cycle = cycle;
  r.time_us = 5000 + cycle * kPeriodUs;
  for (auto& c : r.link_clearance_um) c = INT32_MAX;
  for (const auto& [link, um] : clearances) r.link_clearance_um[link] = um;
  r.outcome = outcome;
  r.link_zones = core::PackZones(r.link_clearance_um, kK, kBand);
  return r;
}

std::vector<core::IncursionEntry> Drain(core::IncursionLog& log) {
  std::vector<core::IncursionEntry> out;
  core::IncursionEntry e{};
  while (core::PopIncursion(log, e)) out.push_back(e);
  return out;
}

TEST(IncursionLog, OneIncursionFromFirstCycleOutToFirstCycleBack) {
  core::IncursionLog log{};
  core::RecordIncursions(log, Cycle(0, {}));
  core::RecordIncursions(log, Cycle(1, {{4, 250000}}));                                // warning
  core::RecordIncursions(log, Cycle(2, {{4, 100000}}, core::FilterOutcome::kSlid));    // stop: at k
  core::RecordIncursions(log, Cycle(3, {{4, 90000}}, core::FilterOutcome::kStuck));    // the minimum
  core::RecordIncursions(log, Cycle(4, {{4, 90000}}, core::FilterOutcome::kBackOut));  // equal: not a new minimum
  core::RecordIncursions(log, Cycle(5, {{4, 299999}}));
  EXPECT_EQ(Drain(log).size(), 0u) << "still within k + w";
  core::RecordIncursions(log, Cycle(6, {{4, kK + kBand + 1}}));  // clear
  const std::vector<core::IncursionEntry> entries = Drain(log);
  ASSERT_EQ(entries.size(), 1u);
  const core::IncursionEntry& e = entries[0];
  EXPECT_EQ(e.sequence, 0u);
  EXPECT_EQ(e.link, 4u);
  EXPECT_EQ(e.zone, core::Zone::kStop);
  EXPECT_EQ(e.start_cycle, 1u);
  EXPECT_EQ(e.start_time_us, 5000 + kPeriodUs);
  EXPECT_EQ(e.duration_us, 5 * kPeriodUs);
  EXPECT_EQ(e.cycles, 5u);
  EXPECT_EQ(e.min_clearance_um, 90000);
  EXPECT_EQ(e.min_cycle, 3u);
  EXPECT_EQ(e.min_outcome, core::FilterOutcome::kStuck);
  const auto bit = [](core::FilterOutcome o) { return 1u << static_cast<unsigned>(o); };
  EXPECT_EQ(e.outcomes, bit(core::FilterOutcome::kFree) | bit(core::FilterOutcome::kSlid) |
                            bit(core::FilterOutcome::kStuck) | bit(core::FilterOutcome::kBackOut));
  EXPECT_EQ(e.end, core::IncursionEnd::kClear);
  EXPECT_EQ(log.overflow, 0u);
}

TEST(IncursionLog, LinksAreTrackedApartAndAWarningOnlyIncursionStaysAWarning) {
  core::IncursionLog log{};
  core::RecordIncursions(log, Cycle(0, {{2, 150000}, {4, 150000}}));
  core::RecordIncursions(log, Cycle(1, {{4, 120000}}));  // link 2 clear again: its entry finishes first
  core::RecordIncursions(log, Cycle(2, {}));
  const std::vector<core::IncursionEntry> entries = Drain(log);
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].link, 2u);
  EXPECT_EQ(entries[0].cycles, 1u);
  EXPECT_EQ(entries[0].duration_us, kPeriodUs);
  EXPECT_EQ(entries[0].zone, core::Zone::kWarning);
  EXPECT_EQ(entries[1].link, 4u);
  EXPECT_EQ(entries[1].min_clearance_um, 120000);
  EXPECT_EQ(entries[1].duration_us, 2 * kPeriodUs);
  EXPECT_EQ(entries[1].sequence, 1u);
}

TEST(IncursionLog, TheRingWrapsKeepsTheNewestAndCountsTheOverwritten) {
  core::IncursionLog log{};
  const std::uint32_t total = core::kIncursionLogCapacity + 5;
  for (std::uint32_t i = 0; i < total; ++i) {  // one short incursion every two cycles, never read
    core::RecordIncursions(log, Cycle(2 * i, {{3, 50000 + static_cast<std::int32_t>(i)}}));
    core::RecordIncursions(log, Cycle(2 * i + 1, {}));
  }
  EXPECT_EQ(log.overflow, 5u);
  EXPECT_EQ(log.next_sequence, total);
  const std::vector<core::IncursionEntry> entries = Drain(log);
  ASSERT_EQ(entries.size(), core::kIncursionLogCapacity);
  for (std::uint32_t i = 0; i < entries.size(); ++i) {
    EXPECT_EQ(entries[i].sequence, 5 + i);  // the oldest five were lost: the gap shows
    EXPECT_EQ(entries[i].min_clearance_um, 50005 + static_cast<std::int32_t>(i));
    EXPECT_EQ(entries[i].start_cycle, 2 * (5 + i));
  }
  // Read while it fills: nothing is lost, and the ring keeps wrapping.
  for (std::uint32_t i = 0; i < 3 * core::kIncursionLogCapacity; ++i) {
    core::RecordIncursions(log, Cycle(1000 + 2 * i, {{1, 1}}));
    core::RecordIncursions(log, Cycle(1001 + 2 * i, {}));
    core::IncursionEntry e{};
    ASSERT_TRUE(core::PopIncursion(log, e));
    EXPECT_EQ(e.sequence, total + i);
    EXPECT_FALSE(core::PopIncursion(log, e));
  }
  EXPECT_EQ(log.overflow, 5u);
}

TEST(IncursionLog, TheRunsEndClosesOpenIncursionsAndUnknownZonesLogNothing) {
  core::IncursionLog log{};
  core::RecordIncursions(log, Cycle(0, {{4, 150000}}));
  core::RecordIncursions(log, Cycle(1, {{4, 140000}}));
  core::TelemetryRecord unknown = Cycle(2, {});
  unknown.link_zones = core::kAllZonesUnknown;  // a boot fault: no clearance
  core::RecordIncursions(log, unknown);         // neither starts nor ends one
  EXPECT_EQ(Drain(log).size(), 0u);
  core::CloseIncursions(log);
  const std::vector<core::IncursionEntry> entries = Drain(log);
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].link, 4u);
  EXPECT_EQ(entries[0].end, core::IncursionEnd::kRunEnd);
  EXPECT_EQ(entries[0].cycles, 2u);
  EXPECT_EQ(entries[0].duration_us, kPeriodUs);  // to the last cycle seen in it
  core::CloseIncursions(log);
  EXPECT_EQ(Drain(log).size(), 0u) << "closed once";
}

}  // namespace
