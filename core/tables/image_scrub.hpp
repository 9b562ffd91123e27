// The periodic ROM test: the table image's CRC-32 recomputed in the
// background, one bounded slice per control cycle, and compared at the end
// of each pass with the value validated at boot: a signature over the whole
// invariable memory, the test IEC 61508-2 (Table A.5) credits with high
// coverage. The image lives in flash, which can lose a bit while the
// controller runs; the boot check alone would never see that.
//
// Detection bound: a pass takes P = ImageScrubCyclesPerPass(size) cycles.
// A bit that flips at any moment is inside the next complete pass, so it is
// reported at most 2P cycles later (ImageScrubDetectionBoundCycles).
//
// Fixed-size state, no heap; the same code runs on the host and the boards,
// so both see the same faults at the same cycles.
#pragma once

#include <cstddef>
#include <cstdint>

namespace core {

// Bytes checked per cycle: about 7,700 Cortex-M7 instructions with the
// table-driven CRC (docs/cycle-budget.md), 4% of the cycle's budget; the
// paper-size image (1.66 MB) is covered in 811 cycles.
inline constexpr std::uint32_t kImageScrubSliceBytes = 2048;

enum class ImageScrubStatus : std::uint8_t {
  kIdle = 0,   // not started: there is no validated image to check
  kScanning,   // a slice was checked; the pass goes on
  kPassOk,     // this slice ended a pass, and the image still matches
  kCorrupted,  // a pass ended with a different CRC: stays so, the scrub stops
};

struct ImageScrubState {
  const std::uint8_t* image;
  std::uint32_t image_bytes;
  std::uint32_t boot_crc;     // the CRC validated at boot
  std::uint32_t position;     // next byte of the current pass
  std::uint32_t running_crc;  // the current pass's CRC so far (not finalised)
  std::uint32_t passes;       // passes completed with a match
  std::uint32_t found_crc;    // what the failing pass computed (0 until then)
  std::uint32_t found_field;  // and the header's CRC field it read
  ImageScrubStatus status;
};

// Starts checking `image_bytes` bytes at `image` (the size the validated
// header declares; at least the 128-byte header, else the scrub stays idle)
// against `boot_crc`, the CRC-32 computed with the header's CRC field as
// zeros, as core::ParseTablesImage does.
void StartImageScrub(ImageScrubState& state, const std::uint8_t* image, std::uint32_t image_bytes,
                     std::uint32_t boot_crc);

// Checks the next slice (at most kImageScrubSliceBytes bytes). At the end of
// a pass the computed CRC and the header's CRC field must both equal
// boot_crc. Idle and corrupted states do nothing.
ImageScrubStatus ScrubImageSlice(ImageScrubState& state);

constexpr std::uint32_t ImageScrubCyclesPerPass(std::uint32_t image_bytes) {
  return image_bytes / kImageScrubSliceBytes + (image_bytes % kImageScrubSliceBytes != 0 ? 1u : 0u);
}

// Cycles from a bit flip to its report, at most.
constexpr std::uint32_t ImageScrubDetectionBoundCycles(std::uint32_t image_bytes) {
  return 2 * ImageScrubCyclesPerPass(image_bytes);
}

// The table-driven CRC-32 the scrub uses (the same value as
// core::Crc32Update, about nine times faster), exposed for its tests.
std::uint32_t Crc32UpdateFast(std::uint32_t crc, const std::uint8_t* data, std::size_t size);

}  // namespace core
