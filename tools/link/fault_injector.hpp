// The link proxy's faults, as a pure function of the seed and the frames in:
// the same seed and the same input sequence give the same output, byte for
// byte. Each command frame gets its own generator, seeded from the seed and
// the frame's index, and always draws the same numbers in this order:
//
//   1 drop        the frame is not forwarded (nothing else applies);
//   2 corrupt     1..3 distinct random bits flipped, the CRC left as it is
//                 (the controller's corruption class);
//   3 masquerade  the source ID changed, the CRC recomputed (a valid frame
//                 from another station: the masquerade class);
//   4 misaddress  the destination ID changed, the CRC recomputed (the
//                 addressing class);
//   5 duplicate   the frame is sent twice (the repetition class);
//   6 reorder     the frame is held back and sent after the next forwarded one;
//   7 delay       the frame (and its copy) is sent delay_ms later.
//
// Each fault fires when its own uniform draw is below its rate. Of 2..4 only
// the first that fires is applied, and 5 only to a frame none of them
// changed: every injected fault then lands in exactly one of the monitor's
// classes, so its counters can be compared with what was injected. 6 fires
// only while no frame is held; 7 only for a frame not held back by 6.
// Datagrams that are not a valid command frame (size, CRC, ...) pass
// unchanged: rewriting their IDs and CRC would launder them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tools::link {

struct FaultRates {
  double drop = 0, corrupt = 0, masquerade = 0, misaddress = 0, duplicate = 0, reorder = 0, delay = 0;
};

struct InjectorConfig {
  FaultRates rates;
  std::uint64_t seed = 1;
  std::uint32_t delay_ms = 100;
};

// What the injector did, per class, in frames (a duplicate counts its extra copy).
struct InjectionCounts {
  std::uint64_t frames_in = 0;
  std::uint64_t frames_out = 0;  // handed out for sending, held frames included once released
  std::uint64_t dropped = 0, corrupted = 0, masqueraded = 0, misaddressed = 0;
  std::uint64_t duplicated = 0, reordered = 0, delayed = 0;
  std::uint64_t passed_invalid = 0;  // not a valid command frame: forwarded unchanged
};

struct Outgoing {
  std::vector<std::uint8_t> bytes;
  std::uint32_t delay_ms = 0;  // 0: now
};

class FaultInjector {
 public:
  explicit FaultInjector(const InjectorConfig& config) : config_(config) {}

  // One datagram from the sender: what to send downstream, in this order.
  std::vector<Outgoing> OnCommand(const std::uint8_t* bytes, std::size_t size);
  // At exit: the frame still held back by a reorder, if any (sent last).
  std::vector<Outgoing> Flush();

  const InjectionCounts& counts() const { return counts_; }
  const InjectorConfig& config() const { return config_; }

 private:
  std::vector<Outgoing> Release(std::vector<Outgoing> out);

  InjectorConfig config_;
  InjectionCounts counts_;
  std::vector<Outgoing> held_;  // a reordered frame and its copy
};

// Throws ToolError naming the option unless every rate is in [0, 1] (the
// command line checks too; this guards every other caller).
void ValidateRates(const FaultRates& rates);

// The rewrites themselves, for the tests. A 40-byte command frame is assumed.
void FlipBits(std::uint8_t* frame, const std::uint32_t* bit_positions, int count);
void RewriteSourceId(std::uint8_t* frame, std::uint32_t source_id);            // CRC recomputed
void RewriteDestinationId(std::uint8_t* frame, std::uint32_t destination_id);  // CRC recomputed

}  // namespace tools::link
