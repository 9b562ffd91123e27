// The transports beneath the operator link, as the link tools use them: one
// frame per UDP datagram, or COBS-framed frames on a TCP byte stream (QEMU's
// -serial tcp:...,server). Both are black channels: they deliver bytes, the
// caller decodes and judges them (core/link). Single-threaded: every handler
// runs on the io_context's thread.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>

#include "core/link/cobs.hpp"
#include "tools/link/endpoint.hpp"

namespace tools::link {

// The receive buffer: larger than any IPv4 UDP payload (65,507 bytes), so
// no datagram is cut. A frame is 40 or 100 bytes; anything else is
// forwarded or refused as it comes.
inline constexpr std::size_t kMaxDatagramBytes = 65536;
// Frames queued for a TCP peer that does not read: beyond this they are
// dropped and counted, so memory stays bounded.
inline constexpr std::size_t kMaxQueuedStreamFrames = 1024;

using FrameHandler = std::function<void(const std::uint8_t* bytes, std::size_t size)>;

struct LinkStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t send_errors = 0;      // refused by the socket, or no peer yet, or the queue full
  std::uint64_t receive_errors = 0;   // e.g. ICMP port unreachable on UDP
  std::uint64_t stream_dropped = 0;   // COBS: malformed frames
  std::uint64_t stream_oversize = 0;  // COBS: frames longer than the deframer's buffer
  bool stream_closed = false;         // TCP: the peer closed or the stream failed
};

class FrameLink {
 public:
  virtual ~FrameLink() = default;
  // Sends one frame; a failure is counted in stats(), never thrown.
  virtual void Send(const std::uint8_t* bytes, std::size_t size) = 0;
  // Starts receiving; on_frame gets each frame's bytes (valid during the call).
  virtual void Start(FrameHandler on_frame) = 0;
  // Runs the io_context until queued output is written or the timeout passes.
  virtual void Drain(boost::asio::io_context& io, std::chrono::milliseconds timeout) = 0;
  const LinkStats& stats() const { return stats_; }

 protected:
  LinkStats stats_;
};

// UDP to one peer (a connected socket: only the peer's datagrams are taken).
std::unique_ptr<FrameLink> ConnectUdp(boost::asio::io_context& io, const LinkAddress& peer);

// COBS over TCP to one peer; throws std::runtime_error naming the address
// when the connection cannot be made.
std::unique_ptr<FrameLink> ConnectCobsTcp(boost::asio::io_context& io, const LinkAddress& peer);

// A bound UDP socket taking datagrams from anyone; Send answers the last
// sender (the proxy's upstream side, the controller's own rule too).
class UdpListenLink : public FrameLink {
 public:
  UdpListenLink(boost::asio::io_context& io, const LinkAddress& local);
  void Send(const std::uint8_t* bytes, std::size_t size) override;
  void Start(FrameHandler on_frame) override;
  void Drain(boost::asio::io_context&, std::chrono::milliseconds) override {}
  std::uint16_t local_port() const { return socket_.local_endpoint().port(); }
  bool has_sender() const { return last_sender_.has_value(); }

 private:
  void Receive();

  boost::asio::ip::udp::socket socket_;
  boost::asio::ip::udp::endpoint from_;
  std::optional<boost::asio::ip::udp::endpoint> last_sender_;
  std::vector<std::uint8_t> buffer_ = std::vector<std::uint8_t>(kMaxDatagramBytes);
  FrameHandler on_frame_;
};

// COBS-encodes one frame and its 0x00 delimiter (what goes on the stream).
std::vector<std::uint8_t> CobsFrame(const std::uint8_t* bytes, std::size_t size);

}  // namespace tools::link
