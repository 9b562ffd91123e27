#include "hal/host/real_time_pacer.hpp"

#include <thread>

namespace hal::host {
namespace {

// A boundary late by more than this many periods is not caught up further
// (the controller latched an overrun long before), as on the boards.
constexpr std::uint64_t kMaxCatchUpPeriods = 1000;

}  // namespace

std::uint64_t RealTimePacer::WaitForNextCycle(SimulatedMachine& machine) {
  const std::chrono::microseconds period(machine.script().settings().period_us);
  if (!started_) {
    started_ = true;
    start_ = std::chrono::steady_clock::now();
    boundaries_ = 0;
    return machine.AdvanceCycle();
  }
  const auto next = start_ + period * static_cast<std::int64_t>(boundaries_ + 1);
  std::this_thread::sleep_until(next);
  const auto elapsed = std::chrono::steady_clock::now() - start_;
  const auto due = static_cast<std::uint64_t>(elapsed / period);  // boundaries passed by now, >= boundaries_ + 1
  std::uint64_t steps = due > boundaries_ ? due - boundaries_ : 1;
  if (steps > kMaxCatchUpPeriods) steps = kMaxCatchUpPeriods;
  std::uint64_t time_us = 0;
  for (std::uint64_t i = 0; i < steps; ++i) time_us = machine.AdvanceCycle();
  boundaries_ += steps;
  return time_us;
}

}  // namespace hal::host
