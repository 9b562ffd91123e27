#include "fake_controller.hpp"

#include <chrono>

#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/address_v4.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>

#include "core/link/link_frame.hpp"

namespace link_test {

namespace asio = boost::asio;
using asio::ip::tcp;
using asio::ip::udp;

namespace {

std::uint64_t NowUs() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

}  // namespace

core::link::LinkConfig TestLinkConfig() {
  core::link::LinkConfig config{kStationId, kMachineId};
  config.timeout_us = 600'000'000;
  config.max_delay_us = 600'000'000;
  return config;
}

FakeController::FakeController(Transport transport)
    : transport_(transport), udp_(io_), acceptor_(io_), stream_(io_), monitor_(TestLinkConfig()) {
  const auto loopback = asio::ip::address_v4::loopback();
  if (transport_ == Transport::kUdp) {
    udp_.open(udp::v4());
    udp_.bind(udp::endpoint(loopback, 0));
    port_ = udp_.local_endpoint().port();
    ReceiveDatagram();
  } else {
    acceptor_.open(tcp::v4());
    acceptor_.bind(tcp::endpoint(loopback, 0));
    acceptor_.listen();
    port_ = acceptor_.local_endpoint().port();
    acceptor_.async_accept(stream_, [this](const boost::system::error_code& ec) {
      if (!ec) ReadStream();
    });
  }
  thread_ = std::thread([this] { io_.run(); });
}

FakeController::~FakeController() { Stop(); }

bool FakeController::WaitForFrames(std::uint64_t count, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (frames_received_ < count && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return frames_received_ >= count;
}

void FakeController::Stop() {
  if (!thread_.joinable()) return;
  asio::post(io_, [this] { io_.stop(); });
  thread_.join();
}

void FakeController::ReceiveDatagram() {
  udp_.async_receive_from(asio::buffer(buffer_), from_, [this](const boost::system::error_code& ec, std::size_t n) {
    if (ec == asio::error::operation_aborted) return;
    if (!ec) Judge(buffer_, n);
    ReceiveDatagram();
  });
}

void FakeController::ReadStream() {
  stream_.async_read_some(asio::buffer(buffer_), [this](const boost::system::error_code& ec, std::size_t n) {
    if (ec) return;  // the peer closed: the test is over
    for (std::size_t i = 0; i < n; ++i) {
      if (deframer_.Push(buffer_[i]) == core::link::DeframeEvent::kFrame) {
        Judge(deframer_.payload(), deframer_.payload_size());
      }
    }
    ReadStream();
  });
}

void FakeController::Judge(const std::uint8_t* bytes, std::size_t size) {
  ++frames_received_;
  monitor_.Accept(bytes, size, NowUs());
  Answer();
}

// A return frame as the controller would send it: the monitor's view, clearances made up.
void FakeController::Answer() {
  core::link::ReturnFrame r{};
  r.machine_id = kMachineId;
  r.last_sequence = monitor_.last_sequence();
  r.status = core::CycleStatus::kRunning;
  r.fault = core::FaultCode::kNone;
  r.link_state = core::link::EvaluateLink(monitor_, NowUs());
  r.manipulator_clearance_um = 1'500'000;
  for (std::size_t i = 0; i < core::kMaxLinks; ++i) r.link_clearance_um[i] = 2'000'000 + static_cast<std::int32_t>(i);
  r.counters = monitor_.counters();
  r.last_good_age_us = core::link::LastGoodAgeUs(monitor_, NowUs());
  std::uint8_t frame[core::link::kReturnFrameBytes];
  core::link::EncodeReturnFrame(r, frame);
  boost::system::error_code ec;
  if (transport_ == Transport::kUdp) {
    udp_.send_to(asio::buffer(frame), from_, 0, ec);
  } else {
    const std::size_t n = core::link::CobsEncode(frame, sizeof frame, answer_, sizeof answer_);
    asio::write(stream_, asio::buffer(answer_, n), ec);
  }
  if (!ec) ++returns_sent_;
}

}  // namespace link_test
