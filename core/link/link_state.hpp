// What the operator link tells the cycle: its state and its counters, one per
// error class of IEC 61784-3 (link_monitor.hpp says which event each counts).
// Kept apart from the frame codec so that the cycle's types can carry them.
#pragma once

#include <cstdint>

namespace core::link {

// The link's counters; the return frame and the telemetry carry them in
// this order.
struct LinkCounters {
  std::uint32_t good;
  std::uint32_t corruption;
  std::uint32_t repetition;
  std::uint32_t loss;  // missing frames, not gaps
  std::uint32_t wrong_order;
  std::uint32_t insertion;
  std::uint32_t delay;
  std::uint32_t masquerade;
  std::uint32_t addressing;

  friend constexpr bool operator==(const LinkCounters&, const LinkCounters&) = default;
};

inline constexpr std::uint32_t kLinkCounterCount = 9;

// The link's state as the cycle sees it.
enum class LinkState : std::uint8_t {
  kOk = 0,
  kDegraded,  // too many bad frames lately (link_monitor.hpp)
  kTimedOut,  // no good frame for the timeout, or none yet
};

const char* LinkStateName(LinkState state);

// The link as one cycle sees it, after the frames received before the step.
struct LinkReport {
  LinkState state;
  std::uint32_t last_good_age_us;  // saturates at 0xFFFFFFFF (also before any good frame)
  std::uint32_t last_sequence;     // of the last good frame; 0 before any
  LinkCounters counters;

  friend constexpr bool operator==(const LinkReport&, const LinkReport&) = default;
};

}  // namespace core::link
