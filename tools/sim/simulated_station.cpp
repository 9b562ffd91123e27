#include "tools/sim/simulated_station.hpp"

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>

#include "tools/common/tool_error.hpp"

namespace tools::sim {
namespace {

constexpr std::uint32_t kMaxIntervalUs = 1000000;
constexpr std::uint32_t kMinIntervalUs = 1000;
constexpr std::uint32_t kMaxLatencyUs = 1000000;
constexpr std::uint64_t kMaxClockOffsetUs = std::uint64_t{1} << 62;

void Require(bool ok, const std::string& field, const std::string& expected) {
  if (!ok) throw ToolError("simulated station", field, "expected " + expected);
}

std::uint64_t Mix(std::uint64_t seed, std::uint64_t stream) {
  return seed * 0x9E3779B97F4A7C15ull + stream * 0xD1B54A32D192ED03ull + 0x5851F42D4C957F2Dull;
}

bool IsLinkFault(core::FaultCode fault) {
  return fault == core::FaultCode::kLinkTimeout || fault == core::FaultCode::kLinkDegraded;
}

}  // namespace

SimulatedStation::SimulatedStation(std::vector<std::uint8_t> script, std::uint32_t machine_id,
                                   const StationLinkModel& link, const StationOperator& op, std::uint32_t script_cycles)
    : script_bytes_(std::move(script)),
      machine_id_(machine_id),
      link_(link),
      op_(op),
      command_rng_(Mix(link.seed, 1)),
      return_rng_(Mix(link.seed, 2)) {
  Require(link.send_interval_us >= kMinIntervalUs && link.send_interval_us <= kMaxIntervalUs, "send interval",
          "1000 .. 1000000 us, found " + std::to_string(link.send_interval_us));
  Require(link.phase_us < link.send_interval_us, "phase",
          "less than the send interval, found " + std::to_string(link.phase_us) + " us");
  Require(link.latency_us <= kMaxLatencyUs, "latency", "at most 1 s, found " + std::to_string(link.latency_us) + " us");
  Require(link.jitter_us <= kMaxLatencyUs, "jitter", "at most 1 s, found " + std::to_string(link.jitter_us) + " us");
  Require(link.loss_rate >= 0 && link.loss_rate <= 1, "loss rate", "a probability in [0, 1]");
  Require(link.clock_offset_us <= kMaxClockOffsetUs, "clock offset", "at most 2^62 us");
  Require(op.ack_frames >= 1 && op.ack_frames <= 1000, "acknowledge frames", "1 .. 1000");
  if (script_.Load(script_bytes_.data(), script_bytes_.size()) != core::Status::kOk) {
    throw ToolError("simulated station", "run script", script_.error());
  }
  const hal::RunSettings& rs = script_.settings();
  period_us_ = rs.period_us;
  station_id_ = rs.link.station_id;
  script_cycles_ = script_cycles == 0 || script_cycles > rs.cycle_count ? rs.cycle_count : script_cycles;
  // The grid reaches back so that its first frame arrives by time 0, at the
  // controller's first cycle, whatever the jitter draws.
  const std::int64_t lead_us = std::int64_t{link.phase_us} + link.latency_us + link.jitter_us;
  const std::int64_t steps = (lead_us + link.send_interval_us - 1) / link.send_interval_us;
  next_send_us_ = std::int64_t{link.phase_us} - steps * link.send_interval_us;
  // The station's clock never reads below zero, even before the machine started.
  Require(link.clock_offset_us >= static_cast<std::uint64_t>(-next_send_us_), "clock offset",
          "at least the send grid's lead before the machine's start, " + std::to_string(-next_send_us_) + " us");
}

std::uint32_t SimulatedStation::DrawJitter(std::mt19937_64& rng) const {
  const std::uint64_t draw = rng();
  return link_.jitter_us == 0 ? 0u : static_cast<std::uint32_t>(draw % (std::uint64_t{link_.jitter_us} + 1));
}

bool SimulatedStation::DrawLoss(std::mt19937_64& rng) const {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return u < link_.loss_rate;
}

bool SimulatedStation::InOutage(std::int64_t t_us) const {
  return link_.outage_from_us != kNoOutage && t_us >= 0 && static_cast<std::uint64_t>(t_us) >= link_.outage_from_us;
}

void SimulatedStation::SeeReturnsUpTo(std::int64_t t_us) {
  while (!returns_.empty() && returns_.front().arrival_us <= t_us) {
    const core::link::ReturnFrame f = returns_.front().frame;
    returns_.pop_front();
    ++stats_.returns_seen;
    // A stale report (from before the last acknowledgement took effect)
    // does not start another recovery: the machine must have taken a frame
    // sent after it and still be holding.
    if (op_.recover && ack_left_ == 0 && f.status == core::CycleStatus::kSafeState && IsLinkFault(f.fault) &&
        f.last_sequence > last_ack_sequence_) {
      ack_left_ = op_.ack_frames;
      ++stats_.recoveries;
    }
  }
}

core::OperatorCommand SimulatedStation::NextCommand(std::int64_t t_us) {
  core::OperatorCommand neutral{};
  if (ack_left_ > 0) {
    --ack_left_;
    ++stats_.ack_frames_sent;
    stats_.paused_us += link_.send_interval_us;
    if (ack_left_ == 0) last_ack_sequence_ = next_sequence_;
    neutral.acknowledge = true;
    return neutral;
  }
  const std::uint64_t t = t_us < 0 ? 0 : static_cast<std::uint64_t>(t_us);
  const std::uint64_t script_us = t > stats_.paused_us ? t - stats_.paused_us : 0;
  const std::uint64_t index = script_us / period_us_;
  if (index >= script_cycles_) {
    if (stats_.script_end_us == kNoOutage) stats_.script_end_us = t;
    if (t - stats_.script_end_us >= linger_us_) finished_ = 1;
    return neutral;
  }
  hal::ScriptedCommand scripted{};
  static_cast<void>(script_.CommandAt(static_cast<std::uint32_t>(index), scripted));
  return scripted.command;
}

void SimulatedStation::SendOne(std::int64_t t_us) {
  SeeReturnsUpTo(t_us);
  core::link::CommandFrame frame{};
  frame.command = NextCommand(t_us);
  frame.sequence = next_sequence_++;
  frame.source_id = station_id_;
  frame.destination_id = machine_id_;
  frame.timestamp_us = static_cast<std::uint64_t>(t_us + static_cast<std::int64_t>(link_.clock_offset_us));
  ++stats_.frames_sent;
  // Both draws every frame, so the outage never shifts the stream.
  const bool lost = DrawLoss(command_rng_);
  const std::uint32_t jitter_us = DrawJitter(command_rng_);
  if (InOutage(t_us)) {
    ++stats_.frames_cut;
    return;
  }
  if (lost) {
    ++stats_.frames_lost;
    return;
  }
  InFlight f{};
  f.sent_us = t_us;
  f.arrival_us = t_us + link_.latency_us + jitter_us;
  f.sequence = frame.sequence;
  core::link::EncodeCommandFrame(frame, f.bytes);
  const auto at = std::upper_bound(in_flight_.begin(), in_flight_.end(), f.arrival_us,
                                   [](std::int64_t a, const InFlight& g) { return a < g.arrival_us; });
  in_flight_.insert(at, f);
}

void SimulatedStation::SendUpTo(std::int64_t now_us) {
  while (next_send_us_ <= now_us) {
    SendOne(next_send_us_);
    next_send_us_ += link_.send_interval_us;
  }
}

core::Status SimulatedStation::Receive(std::uint32_t cycle, std::uint64_t now_us,
                                       std::uint8_t (&buffer)[core::link::kReceiveBufferBytes], std::size_t& size) {
  size = 0;
  const std::int64_t now = static_cast<std::int64_t>(std::min<std::uint64_t>(now_us, kMaxClockOffsetUs));
  SendUpTo(now);
  if (in_flight_.empty() || in_flight_.front().arrival_us > now) return core::Status::kUnavailable;
  const InFlight& f = in_flight_.front();
  std::memcpy(buffer, f.bytes, sizeof f.bytes);
  size = sizeof f.bytes;
  deliveries_.push_back({f.sequence, f.sent_us, f.arrival_us, cycle});
  ++stats_.frames_delivered;
  in_flight_.pop_front();
  return core::Status::kOk;
}

core::Status SimulatedStation::Send(std::uint32_t cycle, const std::uint8_t (&frame)[core::link::kReturnFrameBytes]) {
  ++stats_.returns_sent;
  const std::int64_t t_us = std::int64_t{cycle} * period_us_;
  const bool lost = DrawLoss(return_rng_);
  const std::uint32_t jitter_us = DrawJitter(return_rng_);
  if (lost || InOutage(t_us)) {
    ++stats_.returns_lost;
    return core::Status::kOk;
  }
  ReturnInFlight r{};
  if (core::link::DecodeReturnFrame(frame, sizeof frame, r.frame) != core::link::FrameVerdict::kOk) {
    ++stats_.returns_refused;
    return core::Status::kOk;
  }
  r.arrival_us = t_us + link_.latency_us + jitter_us;
  const auto at = std::upper_bound(returns_.begin(), returns_.end(), r.arrival_us,
                                   [](std::int64_t a, const ReturnInFlight& g) { return a < g.arrival_us; });
  returns_.insert(at, r);
  return core::Status::kOk;
}

}  // namespace tools::sim
