// The operator link's monitor: the safety layer's checks on every command
// frame received, one counter per error class of IEC 61784-3, and the
// reactions the cycle takes from them (timed out, degraded). The channel
// beneath it (UDP, UART) is a black channel: trusted for nothing.
//
// A decoded frame (link_frame.hpp) is checked in this order; the first
// failure counts once in its class and the frame is refused:
//   corruption   the decoder's verdict is not ok (size, magic, version,
//                CRC, reserved bits, axis range);
//   masquerade   source ID is not the configured operator station;
//   addressing   destination ID is not this machine;
//   repetition   sequence equal to the last good one;
//   wrong_order  sequence older than the last good one (modulo 2^32: a
//                difference of 2^31 or more counts as older);
//   insertion    sequence more than kSequenceWindow ahead of the last good
//                one, or a timestamp that runs ahead of the learned sender
//                clock by more than max_delay_us: no real station sends it;
//   delay        the frame's age by the sender clock exceeds max_delay_us.
// An accepted frame that skipped sequence numbers (1 < ahead <= window)
// adds the skipped count to loss. The first good frame is taken as it
// comes (any sequence) and teaches the sender clock offset, offset = now -
// timestamp; a later good frame that arrives faster tightens it (the
// offset is the smallest one-way delay seen, so a slow first frame makes
// later frames look early, never late). After a timeout the link
// resynchronises the same way on the next frame that passes the source and
// destination checks: a station that restarted, or sent on through a long
// outage, is heard again, and the timed-out cycle's safe state still needs
// the operator's acknowledgement at neutral.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/link/link_frame.hpp"

namespace core::link {

inline constexpr std::uint32_t kSequenceWindow = 32;        // frames: 320 ms of loss at 100 Hz
inline constexpr std::uint32_t kDefaultTimeoutUs = 200000;  // no good frame for this long: timed out
inline constexpr std::uint32_t kDefaultMaxDelayUs = 50000;  // a command older than this is stale
// Degraded: more than kDegradedBadFrames bad frames among the last
// kDegradedWindowFrames received (docs/link-format.md says why 3 of 16).
inline constexpr std::uint32_t kDegradedWindowFrames = 16;
inline constexpr std::uint32_t kDegradedBadFrames = 3;

struct LinkConfig {
  std::uint32_t source_id;       // the operator station
  std::uint32_t destination_id;  // this machine (the table image's machine ID)
  std::uint32_t timeout_us = kDefaultTimeoutUs;
  std::uint32_t max_delay_us = kDefaultMaxDelayUs;
};

// Which class a received frame fell into.
enum class FrameEvent : std::uint8_t {
  kGood = 0,
  kCorruption,
  kMasquerade,
  kAddressing,
  kRepetition,
  kWrongOrder,
  kInsertion,
  kDelay,
};

const char* FrameEventName(FrameEvent event);

struct AcceptResult {
  FrameEvent event;
  FrameVerdict verdict;  // the decoder's, for the corruption class
  CommandFrame frame;    // all zero unless event is kGood
};

class LinkMonitor {
 public:
  explicit constexpr LinkMonitor(const LinkConfig& config) : config_(config) {}

  // One received frame's bytes, at the receiver's time now_us.
  AcceptResult Accept(const std::uint8_t* bytes, std::size_t size, std::uint64_t now_us);

  // Once per cycle: the state the cycle acts on.
  LinkState Tick(std::uint64_t now_us) const;

  const LinkCounters& counters() const { return counters_; }
  const LinkConfig& config() const { return config_; }
  bool has_good_frame() const { return has_good_; }
  std::uint64_t last_good_us() const { return last_good_us_; }
  std::uint32_t last_sequence() const { return last_sequence_; }
  // Bit i set: the i-th most recent received frame was bad.
  std::uint32_t recent_bad_mask() const { return recent_bad_; }
  std::uint32_t recent_received() const { return recent_received_; }

 private:
  FrameEvent Classify(const CommandFrame& frame, std::uint64_t now_us);
  FrameEvent Resynchronise(const CommandFrame& frame, std::uint64_t now_us);
  FrameEvent Take(const CommandFrame& frame, std::uint64_t now_us);
  void Record(FrameEvent event);

  LinkConfig config_;
  LinkCounters counters_{};
  bool has_good_ = false;
  std::uint64_t last_good_us_ = 0;
  std::uint32_t last_sequence_ = 0;
  std::uint64_t clock_offset_us_ = 0;  // receiver time minus sender time, modulo 2^64
  std::uint32_t recent_bad_ = 0;
  std::uint32_t recent_received_ = 0;  // saturates at kDegradedWindowFrames
};

// The reactions, pure functions of the monitor and the time.
// Age of the last good frame in µs, saturating at 0xFFFFFFFF (also before
// any good frame).
std::uint32_t LastGoodAgeUs(const LinkMonitor& monitor, std::uint64_t now_us);
// No good frame yet, or none for config().timeout_us or longer.
bool LinkTimedOut(const LinkMonitor& monitor, std::uint64_t now_us);
// More than kDegradedBadFrames bad among the last kDegradedWindowFrames received.
bool LinkDegraded(const LinkMonitor& monitor);
// Timed out wins over degraded.
LinkState EvaluateLink(const LinkMonitor& monitor, std::uint64_t now_us);

}  // namespace core::link
