// Real-time pacing for a live host run: cycle boundaries at whole periods of
// the monotonic clock from the first one. A late wake-up steps the simulated
// plant through every period it missed (up to a bound), as the boards do, so
// the controller sees the late cycle as an overrun, and the plant's time
// stays the wall clock's.
#pragma once

#include <chrono>
#include <cstdint>

#include "hal/common/simulated_machine.hpp"

namespace hal::host {

class RealTimePacer {
 public:
  std::uint64_t WaitForNextCycle(SimulatedMachine& machine);

 private:
  bool started_ = false;
  std::chrono::steady_clock::time_point start_{};
  std::uint64_t boundaries_ = 0;  // periods of the plant stepped so far
};

}  // namespace hal::host
