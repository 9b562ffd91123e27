#include "core/cycle/telemetry_codec.hpp"

#include "core/tables/image_format.hpp"

namespace core {
namespace {

class Writer {
 public:
  explicit Writer(std::uint8_t* out) : p_(out) {}
  void U8(std::uint8_t v) { *p_++ = v; }
  void U16(std::uint16_t v) {
    image::WriteU16(p_, v);
    p_ += 2;
  }
  void U32(std::uint32_t v) {
    image::WriteU32(p_, v);
    p_ += 4;
  }
  void I32(std::int32_t v) {
    image::WriteI32(p_, v);
    p_ += 4;
  }
  void U64(std::uint64_t v) {
    U32(static_cast<std::uint32_t>(v));
    U32(static_cast<std::uint32_t>(v >> 32));
  }
  void Vec(const Vec3Um& v) {
    I32(v.x);
    I32(v.y);
    I32(v.z);
  }
  std::uint8_t* position() const { return p_; }

 private:
  std::uint8_t* p_;
};

}  // namespace

void EncodeTelemetry(const TelemetryRecord& r, std::uint8_t (&out)[kTelemetryBytes]) {
  Writer w(out);
  w.U32(r.cycle);
  w.U64(r.time_us);
  for (const auto& q : r.measured.q) w.I32(q.raw);
  for (const auto& q : r.setpoint.q) w.I32(q.raw);
  w.U16(static_cast<std::uint16_t>(r.command.reach));
  w.U16(static_cast<std::uint16_t>(r.command.swing));
  w.U16(static_cast<std::uint16_t>(r.command.lift));
  w.U16(static_cast<std::uint16_t>(r.command.curl));
  w.U8(r.command.acknowledge ? 1 : 0);
  w.Vec(r.commanded_um);
  w.Vec(r.filtered_um);
  for (const auto c : r.link_clearance_um) w.I32(c);
  w.I32(r.manipulator_clearance_um);
  w.U8(static_cast<std::uint8_t>(r.outcome));
  w.U8(static_cast<std::uint8_t>((r.lambda.x ? 1 : 0) | (r.lambda.y ? 2 : 0) | (r.lambda.z ? 4 : 0)));
  w.U8(static_cast<std::uint8_t>(r.status));
  w.U8(static_cast<std::uint8_t>(r.fault));
  w.U32(r.voxel_reads);
  w.U32(r.contact_spheres);
  w.U8(r.clearance_passes);
  w.U8(static_cast<std::uint8_t>(r.link.state));
  w.U32(r.link.last_good_age_us);
  w.U32(r.link.last_sequence);
  const link::LinkCounters& c = r.link.counters;
  const std::uint32_t counters[link::kLinkCounterCount] = {
      c.good, c.corruption, c.repetition, c.loss, c.wrong_order, c.insertion, c.delay, c.masquerade, c.addressing};
  for (const std::uint32_t v : counters) w.U32(v);
  w.U16(r.approach_scale);
  w.U16(r.link_zones);
  w.I32(r.self_clearance_um);
  w.U8(r.self_pair);
}

void TelemetryToHex(const std::uint8_t (&bytes)[kTelemetryBytes], char (&out)[2 * kTelemetryBytes + 1]) {
  constexpr char kDigits[] = "0123456789abcdef";
  for (std::size_t i = 0; i < kTelemetryBytes; ++i) {
    out[2 * i] = kDigits[bytes[i] >> 4];
    out[2 * i + 1] = kDigits[bytes[i] & 15];
  }
  out[2 * kTelemetryBytes] = '\0';
}

}  // namespace core
