// The link proxy's summary: what came in, what went out, and each injected
// fault per class, as one JSON object (docs/link-tools.md).
#pragma once

#include <cstdint>
#include <string>

#include "tools/link/fault_injector.hpp"
#include "tools/link/frame_link.hpp"

namespace tools::link {

struct ReturnPathCounts {
  std::uint64_t frames_in = 0;       // from the controller
  std::uint64_t without_sender = 0;  // came before any command frame: nowhere to send them
};

std::string ProxyReportJson(const InjectorConfig& config, const InjectionCounts& counts,
                            const ReturnPathCounts& returns, const LinkStats& upstream, const LinkStats& downstream);

}  // namespace tools::link
