// The operator link's host transport: UDP on the loopback interface, one
// frame per datagram, read without blocking (at most
// core::link::kMaxFramesPerCycle per cycle, by the loop). Return frames go
// to a fixed station address if one is given, else to wherever the last
// datagram came from. The safety layer above trusts none of it.
#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <string>

#include "hal/host/host_backend.hpp"

namespace hal::host {

class UdpOperatorLink final : public OperatorTransport {
 public:
  UdpOperatorLink() = default;
  UdpOperatorLink(const UdpOperatorLink&) = delete;
  UdpOperatorLink& operator=(const UdpOperatorLink&) = delete;
  ~UdpOperatorLink() override;

  // Binds 127.0.0.1:port (0: any free port; port() says which). Empty on
  // success, else what failed and why.
  std::string Open(std::uint16_t port);
  // Return frames to 127.0.0.1:port instead of the last sender.
  void ReplyTo(std::uint16_t port);
  std::uint16_t port() const { return port_; }

  core::Status Receive(std::uint32_t cycle, std::uint64_t now_us,
                       std::uint8_t (&buffer)[core::link::kReceiveBufferBytes], std::size_t& size) override;
  core::Status Send(std::uint32_t cycle, const std::uint8_t (&frame)[core::link::kReturnFrameBytes]) override;

  std::uint64_t datagrams() const { return datagrams_; }
  std::uint64_t oversize() const { return oversize_; }
  std::uint64_t return_frames() const { return return_frames_; }

 private:
  int socket_ = -1;
  std::uint16_t port_ = 0;
  bool have_peer_ = false;
  bool fixed_peer_ = false;
  sockaddr_in peer_{};
  std::uint64_t datagrams_ = 0;
  std::uint64_t oversize_ = 0;
  std::uint64_t return_frames_ = 0;
};

}  // namespace hal::host
