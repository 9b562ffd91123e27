// A stand-in for the controller's side of the link, for the link tools'
// tests: it takes command frames on UDP (one per datagram) or a COBS-framed
// TCP stream, judges each with core::link::LinkMonitor, and answers each with
// a return frame carrying the monitor's counters. It runs on its own thread;
// counters() and the rest are read after Stop().
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>

#include "core/link/cobs.hpp"
#include "core/link/link_monitor.hpp"

namespace link_test {

inline constexpr std::uint32_t kStationId = 0x53544E31u;  // the operator tool's default source ID
inline constexpr std::uint32_t kMachineId = 0x1234ABCDu;

// The monitor's config for these tests: the real IDs, but delay and timeout
// rules far beyond any scheduling hiccup of a loaded test machine, so that
// every frame falls in the class of the fault injected into it.
core::link::LinkConfig TestLinkConfig();

class FakeController {
 public:
  enum class Transport { kUdp, kCobsTcp };

  explicit FakeController(Transport transport);
  ~FakeController();
  FakeController(const FakeController&) = delete;
  FakeController& operator=(const FakeController&) = delete;

  std::uint16_t port() const { return port_; }  // bound on 127.0.0.1, chosen by the system
  // Waits until `count` frames have come in (true) or the timeout passed (false).
  bool WaitForFrames(std::uint64_t count, std::chrono::milliseconds timeout) const;
  void Stop();

  const core::link::LinkCounters& counters() const { return monitor_.counters(); }
  std::uint64_t frames_received() const { return frames_received_; }
  std::uint64_t returns_sent() const { return returns_sent_; }
  std::uint32_t last_sequence() const { return monitor_.last_sequence(); }

 private:
  void ReceiveDatagram();
  void ReadStream();
  void Judge(const std::uint8_t* bytes, std::size_t size);
  void Answer();

  boost::asio::io_context io_;
  Transport transport_;
  boost::asio::ip::udp::socket udp_;
  boost::asio::ip::udp::endpoint from_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::ip::tcp::socket stream_;
  core::link::CobsDeframer deframer_;
  std::uint8_t buffer_[2048] = {};
  std::uint8_t answer_[core::link::kCobsMaxPayloadBytes + 8] = {};
  core::link::LinkMonitor monitor_;
  std::uint16_t port_ = 0;
  std::atomic<std::uint64_t> frames_received_{0};
  std::atomic<std::uint64_t> returns_sent_{0};
  std::thread thread_;
};

}  // namespace link_test
