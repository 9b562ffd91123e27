#include "core/link/link_monitor.hpp"

namespace core::link {
namespace {

constexpr std::uint32_t kWindowMask = (1u << kDegradedWindowFrames) - 1u;
static_assert(kDegradedWindowFrames < 32 && kDegradedBadFrames < kDegradedWindowFrames);

constexpr std::uint32_t CountBits(std::uint32_t v) {
  std::uint32_t n = 0;
  for (int b = 0; b < 32; ++b) n += (v >> b) & 1u;
  return n;
}

}  // namespace

const char* FrameEventName(FrameEvent event) {
  switch (event) {
    case FrameEvent::kGood: return "good";
    case FrameEvent::kCorruption: return "corruption";
    case FrameEvent::kMasquerade: return "masquerade";
    case FrameEvent::kAddressing: return "addressing";
    case FrameEvent::kRepetition: return "repetition";
    case FrameEvent::kWrongOrder: return "wrong_order";
    case FrameEvent::kInsertion: return "insertion";
    case FrameEvent::kDelay: return "delay";
  }
  return "unknown";
}

AcceptResult LinkMonitor::Accept(const std::uint8_t* bytes, std::size_t size, std::uint64_t now_us) {
  AcceptResult result{};
  result.verdict = DecodeCommandFrame(bytes, size, result.frame);
  result.event = result.verdict == FrameVerdict::kOk ? Classify(result.frame, now_us) : FrameEvent::kCorruption;
  Record(result.event);
  if (result.event != FrameEvent::kGood) result.frame = CommandFrame{};
  return result;
}

// The checks after decoding, in the order the header lists. A good frame
// updates the sequence, the clock offset and the loss count.
FrameEvent LinkMonitor::Classify(const CommandFrame& frame, std::uint64_t now_us) {
  if (frame.source_id != config_.source_id) return FrameEvent::kMasquerade;
  if (frame.destination_id != config_.destination_id) return FrameEvent::kAddressing;
  if (!has_good_ || now_us - last_good_us_ >= config_.timeout_us) return Resynchronise(frame, now_us);
  const std::uint32_t ahead = frame.sequence - last_sequence_;  // modulo 2^32
  if (ahead == 0) return FrameEvent::kRepetition;
  if (ahead >= 0x80000000u) return FrameEvent::kWrongOrder;
  if (ahead > kSequenceWindow) return FrameEvent::kInsertion;
  // Late by the sender's clock: positive when the frame took longer than
  // the fastest frame so far.
  const auto late_us = static_cast<std::int64_t>(now_us - frame.timestamp_us - clock_offset_us_);
  const std::int64_t max_delay_us = config_.max_delay_us;
  if (late_us > max_delay_us) return FrameEvent::kDelay;
  if (late_us < -max_delay_us) return FrameEvent::kInsertion;
  if (late_us < 0) clock_offset_us_ = now_us - frame.timestamp_us;
  counters_.loss += ahead - 1;
  return Take(frame, now_us);
}

// The first frame, or the first after a timeout: the sequence and the clock
// are learned again (the station may have restarted, or sent on through a
// long outage). Safe because a timed-out link has latched the safe state,
// which only an acknowledgement at neutral clears. The frames the outage
// swallowed count as lost when the sequence tells how many.
FrameEvent LinkMonitor::Resynchronise(const CommandFrame& frame, std::uint64_t now_us) {
  if (has_good_) {
    const std::uint32_t ahead = frame.sequence - last_sequence_;
    if (ahead != 0 && ahead < 0x80000000u) counters_.loss += ahead - 1;
  }
  clock_offset_us_ = now_us - frame.timestamp_us;
  return Take(frame, now_us);
}

FrameEvent LinkMonitor::Take(const CommandFrame& frame, std::uint64_t now_us) {
  has_good_ = true;
  last_good_us_ = now_us;
  last_sequence_ = frame.sequence;
  return FrameEvent::kGood;
}

LinkState LinkMonitor::Tick(std::uint64_t now_us) const { return EvaluateLink(*this, now_us); }

void LinkMonitor::Record(FrameEvent event) {
  std::uint32_t* const counter[] = {&counters_.good,       &counters_.corruption, &counters_.masquerade,
                                    &counters_.addressing, &counters_.repetition, &counters_.wrong_order,
                                    &counters_.insertion,  &counters_.delay};
  const auto index = static_cast<std::size_t>(event);
  if (index < sizeof(counter) / sizeof(counter[0])) ++*counter[index];
  const std::uint32_t bad = event == FrameEvent::kGood ? 0u : 1u;
  recent_bad_ = ((recent_bad_ << 1) | bad) & kWindowMask;
  if (recent_received_ < kDegradedWindowFrames) ++recent_received_;
}

std::uint32_t LastGoodAgeUs(const LinkMonitor& monitor, std::uint64_t now_us) {
  if (!monitor.has_good_frame()) return 0xFFFFFFFFu;
  if (now_us <= monitor.last_good_us()) return 0;
  const std::uint64_t age_us = now_us - monitor.last_good_us();
  return age_us >= 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(age_us);
}

bool LinkTimedOut(const LinkMonitor& monitor, std::uint64_t now_us) {
  return !monitor.has_good_frame() || LastGoodAgeUs(monitor, now_us) >= monitor.config().timeout_us;
}

bool LinkDegraded(const LinkMonitor& monitor) { return CountBits(monitor.recent_bad_mask()) > kDegradedBadFrames; }

LinkState EvaluateLink(const LinkMonitor& monitor, std::uint64_t now_us) {
  if (LinkTimedOut(monitor, now_us)) return LinkState::kTimedOut;
  if (LinkDegraded(monitor)) return LinkState::kDegraded;
  return LinkState::kOk;
}

}  // namespace core::link
