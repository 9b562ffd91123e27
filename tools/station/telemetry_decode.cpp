#include "tools/station/telemetry_decode.hpp"

#include "core/cycle/telemetry_codec.hpp"
#include "core/filter/filter.hpp"
#include "core/link/link_state.hpp"
#include "core/tables/image_format.hpp"

namespace tools::station {
namespace {

class Reader {
 public:
  explicit Reader(const std::uint8_t* p) : p_(p) {}
  std::uint8_t U8() { return *p_++; }
  std::uint16_t U16() {
    const std::uint16_t v = core::image::ReadU16(p_);
    p_ += 2;
    return v;
  }
  std::uint32_t U32() {
    const std::uint32_t v = core::image::ReadU32(p_);
    p_ += 4;
    return v;
  }
  std::int32_t I32() { return static_cast<std::int32_t>(U32()); }
  std::uint64_t U64() {
    const std::uint64_t lo = U32();
    return lo | (static_cast<std::uint64_t>(U32()) << 32);
  }
  core::Vec3Um Vec() {
    core::Vec3Um v{};
    v.x = I32();
    v.y = I32();
    v.z = I32();
    return v;
  }

 private:
  const std::uint8_t* p_;
};

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Known codes are those below `count`; others are shown as numbers.
std::string Named(std::uint8_t code, std::uint8_t count, const char* (*name)(std::uint8_t)) {
  return code < count ? std::string(name(code)) : "code " + std::to_string(code);
}

}  // namespace

bool DecodeTelemetry(const std::uint8_t* bytes, std::size_t size, Telemetry& out) {
  if (bytes == nullptr || size != core::kTelemetryBytes) return false;
  Reader r(bytes);
  core::TelemetryRecord& t = out.record;
  t.cycle = r.U32();
  t.time_us = r.U64();
  for (auto& q : t.measured.q) q.raw = r.I32();
  for (auto& q : t.setpoint.q) q.raw = r.I32();
  t.command.reach = static_cast<std::int16_t>(r.U16());
  t.command.swing = static_cast<std::int16_t>(r.U16());
  t.command.lift = static_cast<std::int16_t>(r.U16());
  t.command.curl = static_cast<std::int16_t>(r.U16());
  t.command.acknowledge = r.U8() != 0;
  t.commanded_um = r.Vec();
  t.filtered_um = r.Vec();
  for (auto& c : t.link_clearance_um) c = r.I32();
  t.manipulator_clearance_um = r.I32();
  out.outcome = r.U8();
  const std::uint8_t lambda = r.U8();
  t.lambda = {(lambda & 1) != 0, (lambda & 2) != 0, (lambda & 4) != 0};
  out.status = r.U8();
  out.fault = r.U8();
  t.voxel_reads = r.U32();
  t.contact_spheres = r.U32();
  t.clearance_passes = r.U8();
  out.link_state = r.U8();
  t.link.last_good_age_us = r.U32();
  t.link.last_sequence = r.U32();
  core::link::LinkCounters& c = t.link.counters;
  for (std::uint32_t* v : {&c.good, &c.corruption, &c.repetition, &c.loss, &c.wrong_order, &c.insertion, &c.delay,
                           &c.masquerade, &c.addressing}) {
    *v = r.U32();
  }
  t.approach_scale = r.U16();
  t.link_zones = r.U16();
  t.self_clearance_um = r.I32();
  t.self_pair = r.U8();
  return true;
}

std::string DecodeTelemetryLine(const std::string& line, Telemetry& out) {
  const std::size_t at = line.find("TLM ");
  if (at == std::string::npos) return "no \"TLM \" in the line";
  std::size_t end = line.size();
  while (end > at + 4 && (line[end - 1] == '\r' || line[end - 1] == ' ' || line[end - 1] == '\n')) --end;
  const std::size_t digits = end - (at + 4);
  if (digits != 2 * core::kTelemetryBytes) {
    return "expected " + std::to_string(2 * core::kTelemetryBytes) + " hex digits after \"TLM \", found " +
           std::to_string(digits);
  }
  std::uint8_t bytes[core::kTelemetryBytes];
  for (std::size_t i = 0; i < core::kTelemetryBytes; ++i) {
    const int hi = HexDigit(line[at + 4 + 2 * i]);
    const int lo = HexDigit(line[at + 5 + 2 * i]);
    if (hi < 0 || lo < 0) return "not a hex digit at character " + std::to_string(at + 4 + 2 * i + 1);
    bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  DecodeTelemetry(bytes, sizeof bytes, out);
  return "";
}

std::string OutcomeName(std::uint8_t code) {
  constexpr auto count = static_cast<std::uint8_t>(core::FilterOutcome::kDeferred) + 1;
  return Named(code, count,
               [](std::uint8_t c) { return core::FilterOutcomeName(static_cast<core::FilterOutcome>(c)); });
}

std::string StatusName(std::uint8_t code) {
  constexpr auto count = static_cast<std::uint8_t>(core::CycleStatus::kAwaitingNeutral) + 1;
  return Named(code, count, [](std::uint8_t c) { return core::CycleStatusName(static_cast<core::CycleStatus>(c)); });
}

std::string FaultName(std::uint8_t code) {
  constexpr auto count = static_cast<std::uint8_t>(core::FaultCode::kLinkDegraded) + 1;
  return Named(code, count, [](std::uint8_t c) { return core::FaultCodeName(static_cast<core::FaultCode>(c)); });
}

std::string LinkStateText(std::uint8_t code) {
  constexpr auto count = static_cast<std::uint8_t>(core::link::LinkState::kTimedOut) + 1;
  return Named(code, count,
               [](std::uint8_t c) { return core::link::LinkStateName(static_cast<core::link::LinkState>(c)); });
}

}  // namespace tools::station
