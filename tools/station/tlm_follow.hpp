// A board's console as it grows: QEMU writes the board's UART0 to a file
// (-serial file:PATH) and the station reads what was appended, like tail -f,
// decoding its "TLM <hex>" lines (the other console lines are skipped). The
// file may not exist yet (the board not booted) and may start again from
// empty (a new run): both are followed.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "tools/station/telemetry_decode.hpp"

namespace tools::station {

inline constexpr std::size_t kMaxConsoleLineBytes = 4096;      // a TLM line is ~600
inline constexpr std::size_t kMaxConsoleReadBytes = 1u << 20;  // per poll: a backlog is read over several

class TlmFollower {
 public:
  explicit TlmFollower(std::string path) : path_(std::move(path)) {}

  // The records of the TLM lines completed since the last call, in order.
  std::vector<Telemetry> Poll();

  const std::string& path() const { return path_; }
  std::uint64_t records() const { return records_; }
  std::uint64_t refused() const { return refused_; }  // TLM lines that did not decode, overlong lines
  const std::string& last_error() const { return last_error_; }

 private:
  void OnLine(std::vector<Telemetry>& out);

  std::string path_;
  std::ifstream file_;
  std::uint64_t offset_ = 0;  // bytes of the file read so far
  std::string line_;
  bool overlong_ = false;  // the current line passed kMaxConsoleLineBytes: skipped to its end
  std::uint64_t records_ = 0, refused_ = 0;
  std::string last_error_;
};

}  // namespace tools::station
