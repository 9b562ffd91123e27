#include "firmware/program_flow.hpp"

namespace firmware {
namespace {

using detail::SignatureOf;

// Proven at compile time: every single flow error gives a signature other
// than the expected one, so none of them can kick the watchdog.
constexpr bool EverySingleErrorDetected() {
  constexpr std::uint32_t n = kCheckpointCount;
  std::uint32_t seq[n + 1] = {};
  for (std::uint32_t k = 0; k < n; ++k) {  // one checkpoint skipped
    std::uint32_t len = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (i != k) seq[len++] = i;
    }
    if (SignatureOf(seq, len) == kExpectedFlowSignature) return false;
  }
  for (std::uint32_t k = 0; k < n; ++k) {  // one checkpoint passed twice
    std::uint32_t len = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      seq[len++] = i;
      if (i == k) seq[len++] = i;
    }
    if (SignatureOf(seq, len) == kExpectedFlowSignature) return false;
  }
  for (std::uint32_t k = 0; k + 1 < n; ++k) {  // two neighbours swapped
    for (std::uint32_t i = 0; i < n; ++i) seq[i] = i;
    seq[k] = k + 1;
    seq[k + 1] = k;
    if (SignatureOf(seq, n) == kExpectedFlowSignature) return false;
  }
  for (std::uint32_t k = 0; k < n; ++k) {  // one checkpoint replaced by a foreign value
    for (std::uint32_t i = 0; i < n; ++i) seq[i] = i;
    seq[k] = n;
    if (SignatureOf(seq, n) == kExpectedFlowSignature) return false;
  }
  return true;
}
static_assert(EverySingleErrorDetected(), "a single program-flow error would go unnoticed");

constexpr std::uint32_t kMaxCounted = 255;

}  // namespace

const char* CheckpointName(Checkpoint checkpoint) {
  switch (checkpoint) {
    case Checkpoint::kCycleStarted: return "cycle_started";
    case Checkpoint::kJointsRead: return "joints_read";
    case Checkpoint::kOperatorRead: return "operator_read";
    case Checkpoint::kRomSliceChecked: return "rom_slice_checked";
    case Checkpoint::kStepped: return "stepped";
    case Checkpoint::kOutputWritten: return "output_written";
    case Checkpoint::kTelemetrySent: return "telemetry_sent";
  }
  return "unknown";
}

void ProgramFlow::Pass(Checkpoint checkpoint) {
  signature_ = detail::Fold(signature_, static_cast<std::uint32_t>(checkpoint));
  if (passed_ < kMaxCounted) ++passed_;
}

FlowVerdict ProgramFlow::EndCycle() {
  const FlowVerdict v{signature_ == kExpectedFlowSignature && passed_ == kCheckpointCount, signature_, passed_};
  signature_ = detail::kFlowSeed;
  passed_ = 0;
  if (!v.in_order) failed_ = true;
  return v;
}

}  // namespace firmware
