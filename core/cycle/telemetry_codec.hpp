// A fixed little-endian byte layout for TelemetryRecord, so host and target
// emit identical bytes whatever their struct padding. The firmware sends
// these bytes as one hex line per cycle ("TLM <hex>"); the simulator writes
// the same line to its trace, and tests compare the two.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cycle/cycle_types.hpp"

namespace core {

inline constexpr std::size_t kTelemetryBytes = 4 + 8 + 16 + 16 + 9 + 12 + 12 + 4 * kMaxLinks + 4 + 1 + 1 + 1 + 1 + 4 +
                                               4 + 1 +                                    //
                                               1 + 4 + 4 + 4 * link::kLinkCounterCount +  // the operator link
                                               2 +                                        // the approach band
                                               2 +                                        // the warning zones
                                               4 + 1;                                     // self-collision

void EncodeTelemetry(const TelemetryRecord& record, std::uint8_t (&out)[kTelemetryBytes]);

// Hex text of the encoded record: 2 * kTelemetryBytes characters plus NUL.
void TelemetryToHex(const std::uint8_t (&bytes)[kTelemetryBytes], char (&out)[2 * kTelemetryBytes + 1]);

}  // namespace core
