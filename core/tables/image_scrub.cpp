#include "core/tables/image_scrub.hpp"

#include "core/tables/crc32.hpp"
#include "core/tables/image_format.hpp"

namespace core {
namespace {

// Slicing by four (Intel's "slicing-by-N" CRC): four 256-entry tables, 4 KiB
// of flash, fold a 32-bit word per step instead of core::Crc32's eight
// shift-and-mask steps per byte, which keeps the per-cycle slice cheap.
// entry[0] is the classic byte table; entry[k][i] is the CRC of byte i
// followed by k zero bytes.
struct Crc32Tables {
  std::uint32_t entry[4][256];
};

constexpr Crc32Tables MakeCrc32Tables() {
  Crc32Tables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int b = 0; b < 8; ++b) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    t.entry[0][i] = c;
  }
  for (int k = 1; k < 4; ++k) {
    for (std::uint32_t i = 0; i < 256; ++i) {
      const std::uint32_t prev = t.entry[k - 1][i];
      t.entry[k][i] = (prev >> 8) ^ t.entry[0][prev & 0xFFu];
    }
  }
  return t;
}

constexpr Crc32Tables kCrc32Tables = MakeCrc32Tables();
static_assert(kCrc32Tables.entry[0][1] == 0x77073096u && kCrc32Tables.entry[0][255] == 0x2D02EF8Du, "CRC-32 table");

constexpr std::uint32_t kCrcFieldBegin = image::offset::kCrc;
constexpr std::uint32_t kCrcFieldEnd = image::offset::kCrc + 4;

}  // namespace

std::uint32_t Crc32UpdateFast(std::uint32_t crc, const std::uint8_t* data, std::size_t size) {
  // One base register per table and a moving pointer: 15 Cortex-M7
  // instructions per word.
  const std::uint32_t* t0 = kCrc32Tables.entry[0];
  const std::uint32_t* t1 = kCrc32Tables.entry[1];
  const std::uint32_t* t2 = kCrc32Tables.entry[2];
  const std::uint32_t* t3 = kCrc32Tables.entry[3];
  const std::uint8_t* p = data;
  const std::uint8_t* const words_end = data + (size & ~std::size_t{3});
  const std::uint8_t* const end = data + size;
  while (p != words_end) {
    // The bytes in stream order, as a little-endian word whatever the host.
    crc ^= image::ReadU32(p);
    p += 4;
    crc = t3[crc & 0xFFu] ^ t2[(crc >> 8) & 0xFFu] ^ t1[(crc >> 16) & 0xFFu] ^ t0[crc >> 24];
  }
  while (p != end) crc = t0[(crc ^ *p++) & 0xFFu] ^ (crc >> 8);
  return crc;
}

void StartImageScrub(ImageScrubState& state, const std::uint8_t* image, std::uint32_t image_bytes,
                     std::uint32_t boot_crc) {
  state = ImageScrubState{};
  if (image == nullptr || image_bytes < image::kHeaderBytes) return;  // stays idle
  state.image = image;
  state.image_bytes = image_bytes;
  state.boot_crc = boot_crc;
  state.running_crc = kCrc32Init;
  state.status = ImageScrubStatus::kScanning;
}

ImageScrubStatus ScrubImageSlice(ImageScrubState& state) {
  if (state.status == ImageScrubStatus::kIdle || state.status == ImageScrubStatus::kCorrupted) return state.status;
  const std::uint32_t begin = state.position;
  const std::uint32_t left = state.image_bytes - begin;  // position < image_bytes between slices
  const std::uint32_t end = begin + (left < kImageScrubSliceBytes ? left : kImageScrubSliceBytes);
  std::uint32_t crc = state.running_crc;
  std::uint32_t i = begin;
  if (i < kCrcFieldEnd) {
    // The header's CRC field counts as zeros, as in ParseTablesImage.
    static constexpr std::uint8_t kZeros[4] = {0, 0, 0, 0};
    if (i < kCrcFieldBegin) {
      const std::uint32_t head_end = end < kCrcFieldBegin ? end : kCrcFieldBegin;
      crc = Crc32UpdateFast(crc, state.image + i, head_end - i);
      i = head_end;
    }
    if (i < end) {
      const std::uint32_t zeros_end = end < kCrcFieldEnd ? end : kCrcFieldEnd;
      crc = Crc32UpdateFast(crc, kZeros, zeros_end - i);
      i = zeros_end;
    }
  }
  crc = Crc32UpdateFast(crc, state.image + i, end - i);

  if (end < state.image_bytes) {
    state.position = end;
    state.running_crc = crc;
    state.status = ImageScrubStatus::kScanning;
    return state.status;
  }
  // End of a pass. The field itself is checked too: it is image bytes as well.
  const std::uint32_t computed = Crc32Finish(crc);
  const std::uint32_t field = image::ReadU32(state.image + kCrcFieldBegin);
  state.position = 0;
  state.running_crc = kCrc32Init;
  if (computed != state.boot_crc || field != state.boot_crc) {
    state.found_crc = computed;
    state.found_field = field;
    state.status = ImageScrubStatus::kCorrupted;
    return state.status;
  }
  ++state.passes;
  state.status = ImageScrubStatus::kPassOk;
  return state.status;
}

}  // namespace core
