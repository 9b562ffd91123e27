#include "tools/link/frame_link.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <utility>

#include <boost/asio/buffer.hpp>
#include <boost/asio/error.hpp>
#include <boost/system/system_error.hpp>
#include <boost/asio/write.hpp>

namespace tools::link {
namespace {

namespace asio = boost::asio;
using asio::ip::tcp;
using asio::ip::udp;

// Errors a datagram socket reports for an earlier send (ICMP port
// unreachable while the peer is not up yet): counted, and receiving goes on.
bool TransientDatagramError(const boost::system::error_code& ec) {
  return ec == asio::error::connection_refused || ec == asio::error::connection_reset ||
         ec == asio::error::host_unreachable || ec == asio::error::network_unreachable;
}

class UdpLink final : public FrameLink {
 public:
  UdpLink(asio::io_context& io, const LinkAddress& peer) : socket_(io) {
    socket_.open(udp::v4());
    socket_.connect(peer.Udp());
    socket_.non_blocking(true);  // a full send buffer is a counted loss, never a stall
  }

  void Send(const std::uint8_t* bytes, std::size_t size) override {
    boost::system::error_code ec;
    socket_.send(asio::buffer(bytes, size), 0, ec);
    if (ec)
      ++stats_.send_errors;
    else
      ++stats_.frames_sent;
  }

  void Start(FrameHandler on_frame) override {
    on_frame_ = std::move(on_frame);
    Receive();
  }

  void Drain(asio::io_context&, std::chrono::milliseconds) override {}

 private:
  void Receive() {
    socket_.async_receive(asio::buffer(buffer_), [this](const boost::system::error_code& ec, std::size_t n) {
      if (ec == asio::error::operation_aborted) return;
      if (ec) {
        ++stats_.receive_errors;
        if (TransientDatagramError(ec)) Receive();
        return;
      }
      on_frame_(buffer_.data(), n);
      Receive();
    });
  }

  udp::socket socket_;
  std::vector<std::uint8_t> buffer_ = std::vector<std::uint8_t>(kMaxDatagramBytes);
  FrameHandler on_frame_;
};

class CobsTcpLink final : public FrameLink {
 public:
  CobsTcpLink(asio::io_context& io, const LinkAddress& peer) : socket_(io) {
    boost::system::error_code ec;
    socket_.connect(peer.Tcp(), ec);
    if (ec) {
      throw std::runtime_error("cannot connect to " + FormatLinkAddress(peer.address, peer.port) +
                               " (TCP, COBS stream): " + ec.message());
    }
    socket_.set_option(tcp::no_delay(true), ec);  // a frame is due now, not with the next one
  }

  void Send(const std::uint8_t* bytes, std::size_t size) override {
    if (stats_.stream_closed || queue_.size() >= kMaxQueuedStreamFrames) {
      ++stats_.send_errors;
      return;
    }
    queue_.push_back(CobsFrame(bytes, size));
    if (!writing_) Write();
  }

  // A delimiter first: it ends whatever the peer's deframer held from an
  // earlier connection (a board's UART keeps its bytes), so the first frame
  // counts. The first frame read may be cut (a board was mid-frame when we
  // connected): it fails its checks like any corrupt frame.
  void Start(FrameHandler on_frame) override {
    on_frame_ = std::move(on_frame);
    const std::uint8_t delimiter = 0x00;
    boost::system::error_code ec;
    asio::write(socket_, asio::buffer(&delimiter, 1), ec);
    if (ec) stats_.stream_closed = true;
    Read();
  }

  void Drain(asio::io_context& io, std::chrono::milliseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    io.restart();
    while (writing_ && std::chrono::steady_clock::now() < deadline) io.run_one_for(std::chrono::milliseconds(10));
  }

 private:
  void Write() {
    writing_ = true;
    asio::async_write(socket_, asio::buffer(queue_.front()), [this](const boost::system::error_code& ec, std::size_t) {
      if (ec == asio::error::operation_aborted) return;
      if (ec) {
        stats_.stream_closed = true;
        stats_.send_errors += queue_.size();
        queue_.clear();
        writing_ = false;
        return;
      }
      ++stats_.frames_sent;
      queue_.pop_front();
      writing_ = !queue_.empty();
      if (writing_) Write();
    });
  }

  void Read() {
    socket_.async_read_some(asio::buffer(read_buffer_), [this](const boost::system::error_code& ec, std::size_t n) {
      if (ec == asio::error::operation_aborted) return;
      if (ec) {  // end of stream or a failure: nothing more will come
        stats_.stream_closed = true;
        return;
      }
      for (std::size_t i = 0; i < n && i < read_buffer_.size(); ++i) {
        if (deframer_.Push(read_buffer_[i]) == core::link::DeframeEvent::kFrame) {
          on_frame_(deframer_.payload(), deframer_.payload_size());
        }
      }
      stats_.stream_dropped = deframer_.dropped();
      stats_.stream_oversize = deframer_.oversize();
      Read();
    });
  }

  tcp::socket socket_;
  std::deque<std::vector<std::uint8_t>> queue_;
  bool writing_ = false;
  core::link::CobsDeframer deframer_;
  std::array<std::uint8_t, 4096> read_buffer_{};
  FrameHandler on_frame_;
};

}  // namespace

std::unique_ptr<FrameLink> ConnectUdp(asio::io_context& io, const LinkAddress& peer) {
  try {
    return std::make_unique<UdpLink>(io, peer);
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("cannot open UDP to " + FormatLinkAddress(peer.address, peer.port) + ": " +
                             e.code().message());
  }
}

std::unique_ptr<FrameLink> ConnectCobsTcp(asio::io_context& io, const LinkAddress& peer) {
  return std::make_unique<CobsTcpLink>(io, peer);
}

UdpListenLink::UdpListenLink(asio::io_context& io, const LinkAddress& local) : socket_(io) {
  boost::system::error_code ec;
  socket_.open(udp::v4(), ec);
  if (!ec) socket_.bind(local.Udp(), ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + FormatLinkAddress(local.address, local.port) +
                             " (UDP): " + ec.message());
  }
  socket_.non_blocking(true);
}

void UdpListenLink::Send(const std::uint8_t* bytes, std::size_t size) {
  if (!last_sender_) {
    ++stats_.send_errors;
    return;
  }
  boost::system::error_code ec;
  socket_.send_to(asio::buffer(bytes, size), *last_sender_, 0, ec);
  if (ec)
    ++stats_.send_errors;
  else
    ++stats_.frames_sent;
}

void UdpListenLink::Start(FrameHandler on_frame) {
  on_frame_ = std::move(on_frame);
  Receive();
}

void UdpListenLink::Receive() {
  socket_.async_receive_from(asio::buffer(buffer_), from_, [this](const boost::system::error_code& ec, std::size_t n) {
    if (ec == asio::error::operation_aborted) return;
    if (ec) {
      ++stats_.receive_errors;
      if (TransientDatagramError(ec)) Receive();
      return;
    }
    last_sender_ = from_;
    on_frame_(buffer_.data(), n);
    Receive();
  });
}

std::vector<std::uint8_t> CobsFrame(const std::uint8_t* bytes, std::size_t size) {
  std::vector<std::uint8_t> out(core::link::CobsEncodedBytes(size) + 1);
  const std::size_t n = core::link::CobsEncode(bytes, size, out.data(), out.size());
  out.resize(n);  // 0 only if out were too small, which its size rules out
  return out;
}

}  // namespace tools::link
