// The inverse of core::EncodeTelemetry (core/cycle/telemetry_codec.hpp) for
// the station: a live run's telemetry datagrams and a board's "TLM <hex>"
// lines. Hostile input: a wrong size or a bad hex digit is refused, and the
// enum bytes are kept as they come (shown as numbers when unknown).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/cycle/cycle_types.hpp"

namespace tools::station {

// The telemetry record with its enum fields as raw bytes: a board may send
// a code this build does not know.
struct Telemetry {
  core::TelemetryRecord record{};
  std::uint8_t outcome = 0;
  std::uint8_t status = 0;
  std::uint8_t fault = 0;
  std::uint8_t link_state = 0;
};

// False unless size is exactly core::kTelemetryBytes.
bool DecodeTelemetry(const std::uint8_t* bytes, std::size_t size, Telemetry& out);

// A "TLM <hex>" line (leading text before "TLM " allowed, trailing CR/space
// ignored). "" on success, else why it was refused.
std::string DecodeTelemetryLine(const std::string& line, Telemetry& out);

// Names of the raw codes ("code 42" for an unknown one).
std::string OutcomeName(std::uint8_t code);
std::string StatusName(std::uint8_t code);
std::string FaultName(std::uint8_t code);
std::string LinkStateText(std::uint8_t code);

}  // namespace tools::station
