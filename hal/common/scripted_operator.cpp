#include "hal/common/scripted_operator.hpp"

#include "core/link/link_monitor.hpp"

namespace hal {
namespace {

// The frame as the fault makes it; true when it still takes its sequence
// number (a good or a corrupted frame).
bool Falsify(ScriptLinkFault fault, std::uint32_t max_delay_us, core::link::CommandFrame& f) {
  switch (fault) {
    case ScriptLinkFault::kNone:
    case ScriptLinkFault::kRepeat:  // with nothing to repeat yet: a good frame
    case ScriptLinkFault::kCorrupt: return true;
    case ScriptLinkFault::kMasquerade: f.source_id ^= 0x00010000u; break;  // another station
    case ScriptLinkFault::kMisaddress: f.destination_id ^= 0x00010000u; break;
    case ScriptLinkFault::kOldSequence: f.sequence -= 2u; break;
    case ScriptLinkFault::kInsertion: f.sequence += 1000u; break;
    case ScriptLinkFault::kDelayed: f.timestamp_us -= 2u * std::uint64_t{max_delay_us}; break;
  }
  return false;
}

}  // namespace

void ScriptedOperator::Start(const RunSettings& settings, std::uint32_t machine_id) {
  *this = ScriptedOperator{};
  station_id_ = settings.link.station_id;
  machine_id_ = machine_id;
  max_delay_us_ = settings.link.max_delay_us != 0 ? settings.link.max_delay_us : core::link::kDefaultMaxDelayUs;
}

// A faulty frame takes no sequence number of its own, so the next good frame
// follows the last good one, except a corrupted one: that was a real frame,
// damaged on the way, so the next good frame shows it as lost too.
bool ScriptedOperator::FrameOf(const RunScript& script, std::uint32_t cycle, std::uint64_t now_us,
                               std::uint8_t (&out)[core::link::kCommandFrameBytes]) {
  ScriptedCommand c{};
  if (!script.CommandAt(cycle, c)) return false;
  if (c.link_lost) {  // sent, and lost on the way: the next frame that arrives shows the gap
    ++next_sequence_;
    return false;
  }
  if (c.link_fault == ScriptLinkFault::kRepeat && have_last_) {
    for (std::size_t i = 0; i < core::link::kCommandFrameBytes; ++i) out[i] = last_[i];
    return true;
  }
  core::link::CommandFrame f{c.command, next_sequence_, station_id_, machine_id_, now_us};
  const bool consumes_sequence = Falsify(c.link_fault, max_delay_us_, f);
  core::link::EncodeCommandFrame(f, out);
  if (c.link_fault == ScriptLinkFault::kCorrupt) out[core::link::command_offset::kAxes] ^= 0x04u;
  if (consumes_sequence) ++next_sequence_;
  if (c.link_fault == ScriptLinkFault::kNone || c.link_fault == ScriptLinkFault::kRepeat) {
    for (std::size_t i = 0; i < core::link::kCommandFrameBytes; ++i) last_[i] = out[i];
    have_last_ = true;
  }
  return true;
}

}  // namespace hal
