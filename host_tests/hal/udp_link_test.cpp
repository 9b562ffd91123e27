// The host's UDP transport for the operator link (hal/host/udp_link.hpp):
// one datagram per frame, never blocking, a longer datagram cut to the
// receive buffer, and return frames to the last sender or a fixed port.
#include "hal/host/udp_link.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

namespace {

// A test's station: a UDP socket on a free loopback port.
class Station {
 public:
  Station() {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a = Loopback(0);
    EXPECT_EQ(bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
    timeval tv{5, 0};  // generous: only a broken transport waits this long
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  ~Station() { close(fd_); }
  Station(const Station&) = delete;
  Station& operator=(const Station&) = delete;

  static sockaddr_in Loopback(std::uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return a;
  }
  void SendTo(std::uint16_t port, const std::vector<std::uint8_t>& bytes) const {
    const sockaddr_in a = Loopback(port);
    ASSERT_EQ(sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a),
              static_cast<ssize_t>(bytes.size()));
  }
  std::vector<std::uint8_t> Receive() const {
    std::vector<std::uint8_t> b(256);
    const ssize_t n = recv(fd_, b.data(), b.size(), 0);
    b.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return b;
  }
  std::uint16_t port() const { return port_; }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

// Receive until a datagram arrives (loopback delivers at once, but the
// scheduler may not run us at once).
core::Status ReceiveWithin(hal::host::UdpOperatorLink& link, std::uint8_t (&buffer)[core::link::kReceiveBufferBytes],
                           std::size_t& size) {
  for (int i = 0; i < 5000; ++i) {
    const core::Status s = link.Receive(0, 0, buffer, size);
    if (s != core::Status::kUnavailable) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return core::Status::kUnavailable;
}

TEST(UdpOperatorLink, DeliversDatagramsOneByOneWithoutBlocking) {
  hal::host::UdpOperatorLink link;
  ASSERT_EQ(link.Open(0), "");
  ASSERT_NE(link.port(), 0);
  std::uint8_t buffer[core::link::kReceiveBufferBytes];
  std::size_t size = 99;
  EXPECT_EQ(link.Receive(0, 0, buffer, size), core::Status::kUnavailable);  // nothing waiting: at once
  EXPECT_EQ(size, 0u);
  Station station;
  station.SendTo(link.port(), std::vector<std::uint8_t>(40, 0x11));
  station.SendTo(link.port(), std::vector<std::uint8_t>(3, 0x22));
  ASSERT_EQ(ReceiveWithin(link, buffer, size), core::Status::kOk);
  EXPECT_EQ(size, 40u);
  EXPECT_EQ(buffer[39], 0x11);
  ASSERT_EQ(ReceiveWithin(link, buffer, size), core::Status::kOk);
  EXPECT_EQ(size, 3u);
  EXPECT_EQ(buffer[0], 0x22);
  EXPECT_EQ(link.datagrams(), 2u);
}

TEST(UdpOperatorLink, ALongerDatagramArrivesCutToTheBufferAndCounted) {
  hal::host::UdpOperatorLink link;
  ASSERT_EQ(link.Open(0), "");
  Station station;
  std::vector<std::uint8_t> big(200);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint8_t>(i);
  station.SendTo(link.port(), big);
  std::uint8_t buffer[core::link::kReceiveBufferBytes];
  std::size_t size = 0;
  ASSERT_EQ(ReceiveWithin(link, buffer, size), core::Status::kOk);
  EXPECT_EQ(size, core::link::kReceiveBufferBytes);  // not a command frame's size: the decoder refuses it
  EXPECT_EQ(buffer[core::link::kReceiveBufferBytes - 1], core::link::kReceiveBufferBytes - 1);
  EXPECT_EQ(link.oversize(), 1u);
}

TEST(UdpOperatorLink, ReturnFramesGoToTheLastSenderOrTheFixedPort) {
  hal::host::UdpOperatorLink link;
  ASSERT_EQ(link.Open(0), "");
  std::uint8_t frame[core::link::kReturnFrameBytes];
  std::memset(frame, 0x5A, sizeof frame);
  EXPECT_EQ(link.Send(0, frame), core::Status::kOk);  // nobody heard yet: nothing sent
  EXPECT_EQ(link.return_frames(), 0u);
  Station a;
  a.SendTo(link.port(), std::vector<std::uint8_t>(40, 0));
  std::uint8_t buffer[core::link::kReceiveBufferBytes];
  std::size_t size = 0;
  ASSERT_EQ(ReceiveWithin(link, buffer, size), core::Status::kOk);
  EXPECT_EQ(link.Send(1, frame), core::Status::kOk);
  const std::vector<std::uint8_t> got = a.Receive();
  ASSERT_EQ(got.size(), core::link::kReturnFrameBytes);
  EXPECT_EQ(got[99], 0x5A);
  Station fixed;
  link.ReplyTo(fixed.port());
  EXPECT_EQ(link.Send(2, frame), core::Status::kOk);
  EXPECT_EQ(fixed.Receive().size(), core::link::kReturnFrameBytes);
  EXPECT_EQ(link.return_frames(), 2u);
}

TEST(UdpOperatorLink, APortInUseIsRefusedWithWhatToDo) {
  hal::host::UdpOperatorLink first;
  ASSERT_EQ(first.Open(0), "");
  hal::host::UdpOperatorLink second;
  const std::string error = second.Open(first.port());
  EXPECT_NE(error.find("cannot listen on UDP 127.0.0.1:" + std::to_string(first.port())), std::string::npos) << error;
  EXPECT_NE(error.find("pick another with --port"), std::string::npos) << error;
}

}  // namespace
