// The text lines of the warning zones, the same on every backend so that
// board and simulator print them byte for byte (docs/firmware.md, "Warning
// zones and the incursion log"):
//   OUT zone=<clear|warning|stop|unknown> lamp=<0..3>
//     the warning output changed; lamp is the output's two bits (bit 0 the
//     warning lamp, bit 1 the stop lamp), as the board read them back;
//   INC seq=<n> link=<l> zone=<warning|stop> cycle=<c> t_us=<t> dur_us=<d>
//       cycles=<n> min_um=<v> at=<c> outcome=<name> seen=<bits> open=<0|1>
//       lost=<n>
//     one finished entry of the incursion log (core/cycle/incursion_log.hpp):
//     its first cycle and time, duration and cycles, minimum clearance, the
//     cycle of the minimum and the filter's outcome there, seen with bit o
//     set for each core::FilterOutcome o of its cycles, open=1 when the run
//     ended during it, and lost the log's overflow counter when it was sent.
// An INC line is at most 195 characters for any run a script can hold
// (10^7 cycles of at most 1 s), within TextLine's 199.
#pragma once

#include <cstdint>

#include "core/cycle/incursion_log.hpp"
#include "core/cycle/warning_zones.hpp"
#include "hal/common/text_line.hpp"

namespace hal {

// The output's bits for a zone: 0 clear, 1 warning, 2 stop, 3 unknown (both lit).
constexpr std::uint32_t WarningLampBits(core::Zone zone) { return static_cast<std::uint32_t>(zone) & 3u; }

TextLine WarningOutputLine(core::Zone zone, std::uint32_t lamp_bits);
TextLine IncursionLine(const core::IncursionEntry& entry, std::uint32_t overflow);

}  // namespace hal
