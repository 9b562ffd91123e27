#include "hal/host/udp_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hal::host {
namespace {

sockaddr_in Loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

}  // namespace

UdpOperatorLink::~UdpOperatorLink() {
  if (socket_ >= 0) close(socket_);
}

std::string UdpOperatorLink::Open(std::uint16_t port) {
  socket_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (socket_ < 0) return std::string("cannot create a UDP socket: ") + std::strerror(errno);
  sockaddr_in a = Loopback(port);
  if (bind(socket_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    return "cannot listen on UDP 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno) +
           (errno == EADDRINUSE ? " (another controller or program uses the port; pick another with --port)" : "");
  }
  socklen_t len = sizeof a;
  if (getsockname(socket_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    return std::string("cannot read the UDP socket's port: ") + std::strerror(errno);
  }
  port_ = ntohs(a.sin_port);
  return "";
}

void UdpOperatorLink::ReplyTo(std::uint16_t port) {
  peer_ = Loopback(port);
  have_peer_ = true;
  fixed_peer_ = true;
}

core::Status UdpOperatorLink::Receive(std::uint32_t, std::uint64_t,
                                      std::uint8_t (&buffer)[core::link::kReceiveBufferBytes], std::size_t& size) {
  size = 0;
  if (socket_ < 0) return core::Status::kFailedPrecondition;
  sockaddr_in from{};
  socklen_t len = sizeof from;
  // MSG_TRUNC: the datagram's true length, so that a longer one is known as such.
  const ssize_t n =
      recvfrom(socket_, buffer, sizeof buffer, MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) {
    // ECONNREFUSED reports an earlier return frame nobody took: not a frame of ours.
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNREFUSED) {
      return core::Status::kUnavailable;
    }
    return core::Status::kDataLoss;  // the loop counts it as a corrupt frame
  }
  ++datagrams_;
  if (!fixed_peer_) {
    peer_ = from;
    have_peer_ = true;
  }
  const auto got = static_cast<std::size_t>(n);
  if (got > sizeof buffer) ++oversize_;
  size = got < sizeof buffer ? got : sizeof buffer;  // a cut datagram: the decoder refuses its size
  return core::Status::kOk;
}

core::Status UdpOperatorLink::Send(std::uint32_t, const std::uint8_t (&frame)[core::link::kReturnFrameBytes]) {
  if (socket_ < 0 || !have_peer_) return core::Status::kOk;  // no station heard yet: nobody to answer
  const ssize_t n =
      sendto(socket_, frame, sizeof frame, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
  if (n != static_cast<ssize_t>(sizeof frame)) return core::Status::kUnavailable;
  ++return_frames_;
  return core::Status::kOk;
}

}  // namespace hal::host
