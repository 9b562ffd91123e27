#include "tools/sim/telemetry_sender.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/cycle/telemetry_codec.hpp"

namespace tools::sim {

TelemetrySender::~TelemetrySender() {
  if (fd_ >= 0) ::close(fd_);
}

std::string TelemetrySender::Open(std::uint16_t port) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) return std::string("cannot create a UDP socket: ") + std::strerror(errno);
  const int flags = ::fcntl(fd_, F_GETFL, 0);
  if (flags < 0 || ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK) != 0) {
    return std::string("cannot make the telemetry socket non-blocking: ") + std::strerror(errno);
  }
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // Connected: send() needs no address, and nothing else can be sent to.
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&to), sizeof to) != 0) {
    return std::string("cannot address 127.0.0.1:") + std::to_string(port) + ": " + std::strerror(errno);
  }
  return "";
}

void TelemetrySender::Send(const core::TelemetryRecord& record) {
  if (fd_ < 0) return;
  std::uint8_t bytes[core::kTelemetryBytes];
  core::EncodeTelemetry(record, bytes);
  // Refused (nobody listens: ICMP port unreachable) or a full buffer: counted, never waited for.
  if (::send(fd_, bytes, sizeof bytes, MSG_DONTWAIT) != static_cast<ssize_t>(sizeof bytes)) ++failed_;
}

}  // namespace tools::sim
