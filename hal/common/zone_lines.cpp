#include "hal/common/zone_lines.hpp"

namespace hal {

TextLine WarningOutputLine(core::Zone zone, std::uint32_t lamp_bits) {
  return TextLine().Text("OUT zone=").Text(core::ZoneName(zone)).Text(" lamp=").Dec(lamp_bits);
}

TextLine IncursionLine(const core::IncursionEntry& e, std::uint32_t overflow) {
  TextLine line;
  line.Text("INC seq=").Dec(e.sequence).Text(" link=").Dec(e.link).Text(" zone=").Text(core::ZoneName(e.zone));
  line.Text(" cycle=").Dec(e.start_cycle).Text(" t_us=").Dec(e.start_time_us);
  line.Text(" dur_us=").Dec(e.duration_us).Text(" cycles=").Dec(e.cycles);
  line.Text(" min_um=").Dec(e.min_clearance_um).Text(" at=").Dec(e.min_cycle);
  line.Text(" outcome=").Text(core::FilterOutcomeName(e.min_outcome)).Text(" seen=").Dec(e.outcomes);
  line.Text(" open=").Dec(e.end == core::IncursionEnd::kRunEnd ? 1 : 0).Text(" lost=").Dec(overflow);
  return line;
}

}  // namespace hal
