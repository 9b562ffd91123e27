#include "core/cycle/incursion_log.hpp"

namespace core {
namespace {

std::uint16_t OutcomeBit(FilterOutcome outcome) {
  const auto o = static_cast<std::uint32_t>(outcome);
  return static_cast<std::uint16_t>(o < 16 ? 1u << o : 0u);
}

void Push(IncursionLog& log, IncursionEntry entry) {
  entry.sequence = log.next_sequence++;
  if (log.count == kIncursionLogCapacity) {  // full: the oldest unread entry is lost
    log.first = (log.first + 1) % kIncursionLogCapacity;
    --log.count;
    ++log.overflow;
  }
  log.ring[(log.first + log.count) % kIncursionLogCapacity] = entry;
  ++log.count;
}

void Finish(IncursionLog& log, IncursionLog::Open& open, std::uint64_t end_time_us, IncursionEnd end) {
  open.entry.duration_us = end_time_us - open.entry.start_time_us;
  open.entry.end = end;
  Push(log, open.entry);
  open.active = false;
}

void Start(IncursionLog::Open& open, std::uint32_t link, const TelemetryRecord& r) {
  open.active = true;
  open.entry = IncursionEntry{};
  open.entry.link = link;
  open.entry.zone = Zone::kClear;
  open.entry.start_cycle = r.cycle;
  open.entry.start_time_us = r.time_us;
  open.entry.min_clearance_um = r.link_clearance_um[link];
  open.entry.min_cycle = r.cycle;
  open.entry.min_outcome = r.outcome;
}

void Extend(IncursionLog::Open& open, std::uint32_t link, Zone zone, const TelemetryRecord& r) {
  IncursionEntry& e = open.entry;
  if (static_cast<std::uint8_t>(zone) > static_cast<std::uint8_t>(e.zone)) e.zone = zone;
  if (r.link_clearance_um[link] < e.min_clearance_um) {
    e.min_clearance_um = r.link_clearance_um[link];
    e.min_cycle = r.cycle;
    e.min_outcome = r.outcome;
  }
  e.outcomes = static_cast<std::uint16_t>(e.outcomes | OutcomeBit(r.outcome));
  ++e.cycles;
  open.last_time_us = r.time_us;
}

}  // namespace

void RecordIncursions(IncursionLog& log, const TelemetryRecord& record) {
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) {
    IncursionLog::Open& open = log.open[l];
    const Zone zone = LinkZone(record.link_zones, l);
    // No clearance computed (a boot fault): nothing to log, nothing ends.
    if (zone == Zone::kUnknown) continue;
    if (zone == Zone::kClear) {
      if (open.active) Finish(log, open, record.time_us, IncursionEnd::kClear);
      continue;
    }
    if (!open.active) Start(open, l, record);
    Extend(open, l, zone, record);
  }
}

void CloseIncursions(IncursionLog& log) {
  for (IncursionLog::Open& open : log.open) {
    if (open.active) Finish(log, open, open.last_time_us, IncursionEnd::kRunEnd);
  }
}

bool PopIncursion(IncursionLog& log, IncursionEntry& out) {
  if (log.count == 0) return false;
  out = log.ring[log.first];
  log.first = (log.first + 1) % kIncursionLogCapacity;
  --log.count;
  return true;
}

}  // namespace core
