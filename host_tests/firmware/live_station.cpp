// A test operator station for a board's live link (docs/firmware.md, "Live
// operator link"): connects to the board's link UART as QEMU serves it on
// TCP, and answers each return frame with the next command frame, COBS-
// framed, in lock step. Between the good frames it injects what a black
// channel may do: a corrupted frame, a repeated one, one to another machine,
// malformed and oversize COBS garbage and a frame cut short, each followed
// by a delimiter, so that the board's deframer must resynchronise.
//
//   stickslip-fw-live-station --tcp 127.0.0.1:P --station-id HEX --machine-id HEX --frames N
//                             --period-us US --returns FILE --expect FILE [--connect-timeout-s S]
//
// Writes FILE (--returns): each return frame received, as hex, one a line;
// and (--expect) what the board must have counted, as key=value lines,
// predicted by running core::link's own deframer and decoder over exactly
// the bytes sent. The timestamps count the return frames received times
// the period, so host load delays frames but never skews the sender clock.
// Exit code 0 when all N frames were sent, 1 if the board went away first,
// 2 on bad input.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "core/link/cobs.hpp"
#include "core/link/link_frame.hpp"
#include "core/link/operator_link.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/tool_error.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;
using core::link::CobsDeframer;
using core::link::DeframeEvent;

std::uint32_t HexId(const tools::CliArgs& args, const std::string& key) {
  const std::string v = args.Value(key);
  std::size_t used = 0;
  unsigned long id = 0;
  try {
    id = std::stoul(v, &used, 16);
  } catch (...) {
    used = 0;
  }
  if (used != v.size() || id == 0 || id > 0xFFFFFFFFul) {
    throw tools::ToolError("command line", key, "expected a non-zero 32-bit hex id, found \"" + v + "\"");
  }
  return static_cast<std::uint32_t>(id);
}

int Connect(const std::string& where, double timeout_s) {
  const std::size_t colon = where.rfind(':');
  if (colon == std::string::npos) throw tools::ToolError("command line", "--tcp", "expected HOST:PORT");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  const int port = std::stoi(where.substr(colon + 1));
  if (port <= 0 || port > 65535 || inet_pton(AF_INET, where.substr(0, colon).c_str(), &addr.sin_addr) != 1) {
    throw tools::ToolError("command line", "--tcp", "expected an IPv4 HOST:PORT, found \"" + where + "\"");
  }
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) break;
    if (connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0) {
      const int one = 1;  // each step at once: no Nagle wait on the ACK of the last
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
      return fd;
    }
    close(fd);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // QEMU not listening yet
  }
  throw tools::ToolError("--tcp", where, "could not connect within " + std::to_string(timeout_s) + " s");
}

// What the station sends, and what the board must make of it.
struct Plan {
  std::uint32_t station_id = 0;
  std::uint32_t machine_id = 0;
  std::uint32_t frames = 0;
  std::uint32_t period_us = 0;
};

struct Expected {
  std::uint32_t good = 0;        // distinct sequences sent
  std::uint32_t repetition = 0;  // the same frame again
  std::uint32_t addressing = 0;  // to another machine
  std::uint32_t payloads = 0;    // frames the deframer completes
  std::uint32_t corruption = 0;  // payloads the decoder refuses
  std::uint32_t dropped = 0;
  std::uint32_t oversize = 0;
  std::uint32_t cut = 0;  // payloads longer than the board's receive buffer
};

// Step i's command: acknowledge at neutral first (the link starts timed
// out), then move, then neutral with acknowledge again to the end.
core::OperatorCommand CommandOf(std::uint32_t i, std::uint32_t frames) {
  core::OperatorCommand c{};
  const bool moving = i >= 10 && i + 60 < frames;
  c.acknowledge = !moving;
  if (moving) {
    c.reach = static_cast<std::int16_t>(i % 100 < 50 ? 300 : -250);
    c.lift = static_cast<std::int16_t>(i % 80 < 40 ? -200 : 250);
    c.swing = static_cast<std::int16_t>(i % 60 < 30 ? 150 : -150);
  }
  return c;
}

Bytes Stuffed(const std::uint8_t* payload, std::size_t size) {
  Bytes out(core::link::CobsEncodedBytes(size) + 1);
  out.resize(core::link::CobsEncode(payload, size, out.data(), out.size()));
  return out;
}

Bytes Frame(const Plan& plan, std::uint32_t i, std::uint64_t stamp_us, std::uint32_t destination) {
  core::link::CommandFrame f{};
  f.command = CommandOf(i, plan.frames);
  f.sequence = i + 1;
  f.source_id = plan.station_id;
  f.destination_id = destination;
  f.timestamp_us = stamp_us;
  std::uint8_t bytes[core::link::kCommandFrameBytes];
  core::link::EncodeCommandFrame(f, bytes);
  return Bytes(bytes, bytes + sizeof(bytes));
}

// Step i's bytes on the wire: injections, then the good frame. A refused
// frame at most every 8 steps: the link's degraded window (4 bad in 16) is
// never reached, so the run stays bit-comparable without latching it.
Bytes StepBytes(const Plan& plan, std::uint32_t i, std::uint64_t stamp_us, Expected& e) {
  const Bytes good = Frame(plan, i, stamp_us, plan.machine_id);
  const Bytes wire = Stuffed(good.data(), good.size());
  Bytes out;
  auto add = [&out](const Bytes& b) { out.insert(out.end(), b.begin(), b.end()); };
  if (i % 24 == 4) {  // one bit flipped after the CRC
    Bytes bad = good;
    bad[10] ^= 0x04;
    add(Stuffed(bad.data(), bad.size()));
  }
  if (i % 48 == 20) {  // valid, but for another machine
    const Bytes other = Frame(plan, i, stamp_us, plan.machine_id + 1);
    add(Stuffed(other.data(), other.size()));
    ++e.addressing;
  }
  if (i % 48 == 44) {  // two frames run together: longer than the board's buffer, handed on cut
    Bytes twice = good;
    twice.insert(twice.end(), good.begin(), good.end());
    add(Stuffed(twice.data(), twice.size()));
  }
  if (i % 48 == 8) add({0x00, 0x05, 0x11, 0x22, 0x00});  // a code byte running past the end
  if (i % 48 == 40) {                                    // longer than any frame
    add({0x00});
    add(Bytes(200, 0xAA));
    add({0x00});
  }
  if (i % 48 == 28) {  // the first half of the frame, then a delimiter
    add(Bytes(wire.begin(), wire.begin() + 20));
    add({0x00});
  }
  add(wire);
  ++e.good;
  if (i % 24 == 12) {  // the same frame again
    add(wire);
    ++e.repetition;
  }
  return out;
}

// What the board's deframer and decoder make of `bytes`: the prediction.
void Predict(const Bytes& bytes, CobsDeframer& deframer, Expected& e) {
  for (const std::uint8_t b : bytes) {
    const DeframeEvent ev = deframer.Push(b);
    if (ev == DeframeEvent::kDropped) ++e.dropped;
    if (ev == DeframeEvent::kOversize) ++e.oversize;
    if (ev != DeframeEvent::kFrame) continue;
    ++e.payloads;
    const std::size_t n = deframer.payload_size();
    const std::size_t kept = n < core::link::kReceiveBufferBytes ? n : core::link::kReceiveBufferBytes;
    if (kept < n) ++e.cut;
    core::link::CommandFrame f{};
    if (core::link::DecodeCommandFrame(deframer.payload(), kept, f) != core::link::FrameVerdict::kOk) ++e.corruption;
  }
}

void SendAll(int fd, const Bytes& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) throw tools::ToolError("--tcp", "send", "the board closed the link");
    sent += static_cast<std::size_t>(n);
  }
}

struct Receiver {
  CobsDeframer deframer;
  std::vector<std::string> returns;
  std::uint32_t undecodable = 0;

  // Reads what is there (waiting up to wait_ms); false at end of stream.
  bool Read(int fd, int wait_ms) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, wait_ms) <= 0) return true;
    std::uint8_t buf[4096];
    const ssize_t n = recv(fd, buf, sizeof(buf), 0);
    if (n <= 0) return false;
    for (ssize_t i = 0; i < n; ++i) {
      if (deframer.Push(buf[i]) != DeframeEvent::kFrame) continue;
      core::link::ReturnFrame r{};
      if (core::link::DecodeReturnFrame(deframer.payload(), deframer.payload_size(), r) !=
          core::link::FrameVerdict::kOk) {
        ++undecodable;  // the frame QEMU was sending when we connected, cut
        continue;
      }
      static constexpr char kHex[] = "0123456789abcdef";
      std::string hex;
      for (std::size_t k = 0; k < deframer.payload_size(); ++k) {
        hex += kHex[deframer.payload()[k] >> 4];
        hex += kHex[deframer.payload()[k] & 15];
      }
      returns.push_back(hex);
    }
    return true;
  }
};

int Run(const tools::CliArgs& args) {
  Plan plan;
  plan.station_id = HexId(args, "--station-id");
  plan.machine_id = HexId(args, "--machine-id");
  plan.frames = static_cast<std::uint32_t>(args.Number("--frames", 300, 1, 100000));
  plan.period_us = static_cast<std::uint32_t>(args.Number("--period-us", 10000, 20, 1000000));
  const int fd = Connect(args.Value("--tcp"), args.Number("--connect-timeout-s", 20, 0.1, 600));
  Receiver rx;
  Expected e;
  CobsDeframer predictor;
  SendAll(fd, {0x00});  // whatever the board's deframer held is ended here
  Predict({0x00}, predictor, e);
  std::uint32_t step = 0;
  std::size_t answered = 0;  // return frames seen when the last step was sent
  bool open = true;
  while (open && step < plan.frames) {
    open = rx.Read(fd, 20);
    // One step for each return frame, or for each batch of them if this
    // process fell behind: never ahead of the board, whatever the load.
    if (!open || rx.returns.size() <= answered) continue;
    answered = rx.returns.size();
    const Bytes bytes = StepBytes(plan, step, std::uint64_t{plan.period_us} * answered, e);
    Predict(bytes, predictor, e);
    SendAll(fd, bytes);
    ++step;
  }
  // The sender stops; the board's link times out; read to the run's end.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (open && std::chrono::steady_clock::now() < give_up) open = rx.Read(fd, 200);
  close(fd);

  std::ofstream returns(args.Value("--returns"));
  for (const std::string& r : rx.returns) returns << r << "\n";
  std::ofstream expect(args.Value("--expect"));
  expect << "steps=" << step << "\ngood=" << e.good << "\nrepetition=" << e.repetition
         << "\naddressing=" << e.addressing << "\npayloads=" << e.payloads << "\ncorruption=" << e.corruption
         << "\ndropped=" << e.dropped << "\noversize=" << e.oversize << "\ncut=" << e.cut
         << "\nreturn_frames=" << rx.returns.size() << "\nundecodable_returns=" << rx.undecodable << "\n";
  std::cout << "station: " << step << " of " << plan.frames << " steps sent, " << rx.returns.size()
            << " return frames received\n";
  return step == plan.frames && returns && expect ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(tools::CliArgs(argc, argv, 1,
                              {"--tcp", "--station-id", "--machine-id", "--frames", "--period-us", "--returns",
                               "--expect", "--connect-timeout-s"},
                              {}));
  } catch (const tools::ToolError& e) {
    std::cerr << "stickslip-fw-live-station: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stickslip-fw-live-station: " << e.what() << "\n";
    return 2;
  }
}
