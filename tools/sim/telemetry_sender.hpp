// A live run's telemetry stream: each cycle's record, encoded as the
// firmware's "TLM" line carries it (core/cycle/telemetry_codec.hpp), as one
// UDP datagram to a port on the loopback. Fire and forget: a station that is
// not listening costs the run nothing, and a send never blocks the cycle.
#pragma once

#include <cstdint>
#include <string>

#include "core/cycle/cycle_types.hpp"

namespace tools::sim {

class TelemetrySender {
 public:
  TelemetrySender() = default;
  TelemetrySender(const TelemetrySender&) = delete;
  TelemetrySender& operator=(const TelemetrySender&) = delete;
  ~TelemetrySender();

  // "" on success, else what failed.
  std::string Open(std::uint16_t port);
  void Send(const core::TelemetryRecord& record);
  std::uint64_t failed_sends() const { return failed_; }

 private:
  int fd_ = -1;
  std::uint64_t failed_ = 0;
};

}  // namespace tools::sim
