// The transports the link tools share, on loopback in one process: frames
// through UDP and through the COBS stream (garbage on the stream costs only
// the frame it hits), and a listener answers whoever spoke last.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>

#include "core/link/cobs.hpp"
#include "tools/link/frame_link.hpp"

namespace {

namespace asio = boost::asio;
using asio::ip::tcp;
using asio::ip::udp;
using Bytes = std::vector<std::uint8_t>;

const asio::ip::address kLoopback = asio::ip::address_v4::loopback();

// Runs the loop until `done` or a generous deadline (a slow machine only waits longer).
bool RunUntil(asio::io_context& io, const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!done() && std::chrono::steady_clock::now() < deadline) io.run_one_for(std::chrono::milliseconds(20));
  return done();
}

Bytes Pattern(std::size_t size, std::uint8_t seed) {
  Bytes b(size);
  for (std::size_t i = 0; i < size; ++i) b[i] = static_cast<std::uint8_t>(seed + 37 * i);  // has zeros
  return b;
}

TEST(FrameLink, CobsStreamCarriesFramesBothWaysAndResynchronises) {
  asio::io_context io;
  tcp::acceptor acceptor(io, tcp::endpoint(kLoopback, 0));
  auto link = tools::link::ConnectCobsTcp(io, {kLoopback, acceptor.local_endpoint().port()});
  tcp::socket peer(io);
  acceptor.accept(peer);

  std::vector<Bytes> got;
  link->Start([&](const std::uint8_t* b, std::size_t n) { got.emplace_back(b, b + n); });
  const Bytes a = Pattern(100, 1), b = Pattern(40, 2);
  Bytes stream = tools::link::CobsFrame(a.data(), a.size());
  const Bytes garbage = {0x05, 0x11, 0x22, 0x00};  // a code byte running past its frame's end
  stream.insert(stream.end(), garbage.begin(), garbage.end());
  const Bytes fb = tools::link::CobsFrame(b.data(), b.size());
  stream.insert(stream.end(), fb.begin(), fb.end());
  asio::write(peer, asio::buffer(stream));
  ASSERT_TRUE(RunUntil(io, [&] { return got.size() == 2; }));
  EXPECT_EQ(got[0], a);
  EXPECT_EQ(got[1], b);
  EXPECT_EQ(link->stats().stream_dropped, 1u);

  link->Send(b.data(), b.size());
  link->Send(a.data(), a.size());
  link->Drain(io, std::chrono::seconds(30));
  EXPECT_EQ(link->stats().frames_sent, 2u);
  core::link::CobsDeframer deframer;
  std::vector<Bytes> sent;
  std::uint8_t byte = 0xFF;
  // A delimiter before the first frame: it ends what a board's deframer held from before.
  ASSERT_EQ(asio::read(peer, asio::buffer(&byte, 1)), 1u);
  EXPECT_EQ(byte, 0x00);
  while (sent.size() < 2 && asio::read(peer, asio::buffer(&byte, 1)) == 1) {
    if (deframer.Push(byte) == core::link::DeframeEvent::kFrame) {
      sent.emplace_back(deframer.payload(), deframer.payload() + deframer.payload_size());
    }
  }
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0], b);
  EXPECT_EQ(sent[1], a);
}

TEST(FrameLink, CobsStreamRefusedConnectionNamesTheAddress) {
  asio::io_context io;
  std::uint16_t port = 0;
  {
    tcp::acceptor closed(io, tcp::endpoint(kLoopback, 0));
    port = closed.local_endpoint().port();
  }
  try {
    tools::link::ConnectCobsTcp(io, {kLoopback, port});
    ADD_FAILURE() << "connected to a closed port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(port)), std::string::npos) << e.what();
  }
}

TEST(FrameLink, UdpToAListenerAndBack) {
  asio::io_context io;
  tools::link::UdpListenLink listener(io, {kLoopback, 0});
  const Bytes early = Pattern(100, 3);
  listener.Send(early.data(), early.size());  // nobody has spoken yet: nowhere to send
  EXPECT_EQ(listener.stats().send_errors, 1u);

  auto sender = tools::link::ConnectUdp(io, {kLoopback, listener.local_port()});
  std::vector<Bytes> at_listener, at_sender;
  listener.Start([&](const std::uint8_t* b, std::size_t n) {
    at_listener.emplace_back(b, b + n);
    listener.Send(b, n);  // an echo, to the last sender
  });
  sender->Start([&](const std::uint8_t* b, std::size_t n) { at_sender.emplace_back(b, b + n); });
  const Bytes frame = Pattern(40, 4);
  sender->Send(frame.data(), frame.size());
  ASSERT_TRUE(RunUntil(io, [&] { return at_sender.size() == 1; }));
  EXPECT_TRUE(listener.has_sender());
  ASSERT_EQ(at_listener.size(), 1u);
  EXPECT_EQ(at_listener[0], frame);
  EXPECT_EQ(at_sender[0], frame);
}

}  // namespace
