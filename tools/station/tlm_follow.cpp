#include "tools/station/tlm_follow.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace tools::station {

std::vector<Telemetry> TlmFollower::Poll() {
  std::vector<Telemetry> out;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path_, ec);
  if (ec) return out;                        // not there (yet)
  if (size < offset_ || !file_.is_open()) {  // started again, or first seen
    file_.close();
    file_.clear();
    file_.open(path_, std::ios::binary);
    if (!file_) return out;
    offset_ = 0;
    line_.clear();
    overlong_ = false;
  }
  if (size == offset_) return out;
  file_.clear();
  file_.seekg(static_cast<std::streamoff>(offset_));
  std::vector<char> chunk(static_cast<std::size_t>(std::min<std::uintmax_t>(size - offset_, kMaxConsoleReadBytes)));
  file_.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
  const auto got = static_cast<std::size_t>(file_.gcount());
  offset_ += got;
  for (std::size_t i = 0; i < got; ++i) {
    const char c = chunk[i];
    if (c == '\n') {
      if (!overlong_) OnLine(out);
      line_.clear();
      overlong_ = false;
    } else if (!overlong_ && line_.size() >= kMaxConsoleLineBytes) {
      overlong_ = true;
      ++refused_;
      last_error_ = "a console line longer than " + std::to_string(kMaxConsoleLineBytes) + " bytes";
      line_.clear();
    } else if (!overlong_) {
      line_.push_back(c);
    }
  }
  return out;
}

void TlmFollower::OnLine(std::vector<Telemetry>& out) {
  if (line_.rfind("TLM ", 0) != 0) return;  // the console's other lines
  Telemetry t;
  const std::string error = DecodeTelemetryLine(line_, t);
  if (!error.empty()) {
    ++refused_;
    last_error_ = error;
    return;
  }
  ++records_;
  out.push_back(t);
}

}  // namespace tools::station
