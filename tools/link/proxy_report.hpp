// The link proxy's summary: what came in, what went out, and each injected
// fault per class, as one JSON object (docs/link-tools.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "tools/link/fault_injector.hpp"
#include "tools/link/frame_link.hpp"

namespace tools::link {

// Frames held for --delay at once: beyond this a frame is sent at once and
// counted, so a flood cannot grow the proxy's memory without bound.
inline constexpr std::size_t kMaxDelayedFrames = 65536;

// What the proxy itself counts, beside the injector and the transports.
struct ProxyCounts {
  std::uint64_t return_frames_in = 0;        // from the controller
  std::uint64_t returns_without_sender = 0;  // came before any command frame: nowhere to send them
  std::uint64_t delay_queue_full = 0;        // due a delay, sent at once (kMaxDelayedFrames held)
};

std::string ProxyReportJson(const InjectorConfig& config, const InjectionCounts& counts, const ProxyCounts& proxy,
                            const LinkStats& upstream, const LinkStats& downstream);

}  // namespace tools::link
