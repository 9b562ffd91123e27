// Program-flow monitoring (IEC 61508-7 A.9, "logical monitoring of program
// sequence"): every control cycle passes fixed checkpoints in a fixed order,
// each folding its own key into a signature. Before the watchdog is kicked
// the signature must equal the one the correct order gives, so a skipped,
// repeated, swapped or foreign checkpoint withholds the kick. The watchdog
// (hal::KickWatchdog, windowed on the boards) then sees both a cycle that
// stalls and one that runs out of order.
//
// Pure: no HAL, no globals; the controller loop owns one ProgramFlow.
#pragma once

#include <cstdint>

namespace firmware {

// The checkpoints of one cycle, in the order the loop passes them.
enum class Checkpoint : std::uint8_t {
  kCycleStarted = 0,  // the period boundary was waited for
  kJointsRead,
  kOperatorRead,
  kRomSliceChecked,  // one slice of the periodic ROM test
  kStepped,          // core::Step ran
  kOutputWritten,    // setpoints or the safe state went out
  kTelemetrySent,
};
inline constexpr std::uint32_t kCheckpointCount = 7;

const char* CheckpointName(Checkpoint checkpoint);

namespace detail {

inline constexpr std::uint32_t kFlowSeed = 0x5EED0F10u;
// One key per checkpoint, pairwise far apart in Hamming distance; a value
// outside the enum folds in kForeignKey.
inline constexpr std::uint32_t kCheckpointKey[kCheckpointCount] = {
    0x8F1BBCDCu, 0x6ED9EBA1u, 0xCA62C1D6u, 0x5A827999u, 0x3C6EF372u, 0xA54FF53Au, 0x510E527Fu,
};
inline constexpr std::uint32_t kForeignKey = 0x9B05688Cu;

// Rotating before each key makes the signature depend on the order.
constexpr std::uint32_t Fold(std::uint32_t signature, std::uint32_t index) {
  const std::uint32_t key = index < kCheckpointCount ? kCheckpointKey[index] : kForeignKey;
  return ((signature << 5) | (signature >> 27)) ^ key;
}

// The signature of the given sequence of checkpoint indices.
constexpr std::uint32_t SignatureOf(const std::uint32_t* indices, std::uint32_t count) {
  std::uint32_t s = kFlowSeed;
  for (std::uint32_t i = 0; i < count; ++i) s = Fold(s, indices[i]);
  return s;
}

constexpr std::uint32_t ExpectedSignature() {
  std::uint32_t s = kFlowSeed;
  for (std::uint32_t i = 0; i < kCheckpointCount; ++i) s = Fold(s, i);
  return s;
}

}  // namespace detail

inline constexpr std::uint32_t kExpectedFlowSignature = detail::ExpectedSignature();

struct FlowVerdict {
  bool in_order;              // every checkpoint passed exactly once, in order
  std::uint32_t signature;    // what this cycle accumulated
  std::uint32_t checkpoints;  // how many checkpoints it passed (saturates)
};

class ProgramFlow {
 public:
  // Not inline on purpose: the probes of host_tests/firmware intercept it at
  // link time (--wrap) to skip a checkpoint in the real loop.
  void Pass(Checkpoint checkpoint);

  // This cycle's verdict; starts the next cycle's record. A cycle out of
  // order marks the flow failed for good.
  FlowVerdict EndCycle();

  bool failed() const { return failed_; }

 private:
  std::uint32_t signature_ = detail::kFlowSeed;
  std::uint32_t passed_ = 0;
  bool failed_ = false;
};

}  // namespace firmware
