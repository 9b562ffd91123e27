// The run script's operator as a transport: each cycle it sends the
// script's command as a command frame, addressed and sequenced as an
// operator station would, into the same decoder a radio or a network feeds
// (core/link/operator_link.hpp). A cycle may send no frame (the script's
// link loss) or a faulty one (the script's injected link fault), so every
// error class of the link can be played on the host and on the boards alike.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/link/link_frame.hpp"
#include "hal/common/run_script.hpp"

namespace hal {

class ScriptedOperator {
 public:
  // `machine_id`: the machine the station addresses (the table image's ID).
  void Start(const RunSettings& settings, std::uint32_t machine_id);

  // The frame the script sends in `cycle` at now_us, if any: false when the
  // script loses the link in that cycle or has no such cycle.
  bool FrameOf(const RunScript& script, std::uint32_t cycle, std::uint64_t now_us,
               std::uint8_t (&out)[core::link::kCommandFrameBytes]);

 private:
  std::uint32_t station_id_ = 0;
  std::uint32_t machine_id_ = 0;
  std::uint32_t max_delay_us_ = 0;
  std::uint32_t next_sequence_ = 1;
  bool have_last_ = false;
  std::uint8_t last_[core::link::kCommandFrameBytes] = {};
};

}  // namespace hal
