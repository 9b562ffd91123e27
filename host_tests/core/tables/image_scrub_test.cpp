// The periodic ROM test (core/tables/image_scrub.hpp): the incremental CRC
// equals the boot check's, a good image never fails over many passes, and a
// bit flipped at any cycle, anywhere in the image, is reported no later
// than ImageScrubDetectionBoundCycles after the flip, and never before it.
#include "core/tables/image_scrub.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "core/tables/crc32.hpp"
#include "core/tables/image_format.hpp"
#include "core/tables/tables_view.hpp"

namespace {

using core::ImageScrubStatus;
using core::kImageScrubSliceBytes;

// Random bytes with a valid CRC field, as a validated image has: the scrub
// needs no more of the format than that.
std::vector<std::uint8_t> RandomImage(std::size_t bytes, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> img(bytes);
  for (auto& b : img) b = static_cast<std::uint8_t>(rng());
  core::image::WriteU32(img.data() + core::image::offset::kCrc, core::image::ComputeImageCrc(img.data(), img.size()));
  return img;
}

std::uint32_t BootCrc(const std::vector<std::uint8_t>& img) {
  return core::image::ReadU32(img.data() + core::image::offset::kCrc);
}

TEST(ImageScrub, FastCrcEqualsTheBitwiseOne) {
  std::mt19937 rng(7);
  for (std::size_t len : {0u, 1u, 3u, 4u, 5u, 255u, 1024u, 4099u}) {
    std::vector<std::uint8_t> data(len);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    EXPECT_EQ(core::Crc32UpdateFast(core::kCrc32Init, data.data(), len),
              core::Crc32Update(core::kCrc32Init, data.data(), len))
        << len << " bytes";
  }
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(core::Crc32Finish(core::Crc32UpdateFast(core::kCrc32Init, check, 9)), 0xCBF43926u);  // zlib's check value
}

TEST(ImageScrub, BoundsFollowFromTheSliceSize) {
  EXPECT_EQ(core::ImageScrubCyclesPerPass(kImageScrubSliceBytes), 1u);
  EXPECT_EQ(core::ImageScrubCyclesPerPass(kImageScrubSliceBytes + 1), 2u);
  EXPECT_EQ(core::ImageScrubDetectionBoundCycles(3 * kImageScrubSliceBytes), 6u);
  // The firmware tests' paper-size image, 1,660,784 bytes (docs/reliability.md).
  EXPECT_EQ(core::ImageScrubCyclesPerPass(1660784), 811u);
  EXPECT_EQ(core::ImageScrubDetectionBoundCycles(1660784), 1622u);
}

TEST(ImageScrub, GoodImagePassesEveryTimeOverManyPasses) {
  for (std::size_t bytes : {std::size_t{core::image::kHeaderBytes}, std::size_t{kImageScrubSliceBytes},
                            std::size_t{10 * kImageScrubSliceBytes + 77}}) {
    const auto img = RandomImage(bytes, static_cast<std::uint32_t>(bytes));
    core::ImageScrubState s{};
    core::StartImageScrub(s, img.data(), static_cast<std::uint32_t>(bytes), BootCrc(img));
    ASSERT_EQ(s.status, ImageScrubStatus::kScanning);
    const std::uint32_t per_pass = core::ImageScrubCyclesPerPass(static_cast<std::uint32_t>(bytes));
    for (std::uint32_t cycle = 1; cycle <= 200 * per_pass; ++cycle) {
      const ImageScrubStatus r = core::ScrubImageSlice(s);
      ASSERT_EQ(r, cycle % per_pass == 0 ? ImageScrubStatus::kPassOk : ImageScrubStatus::kScanning)
          << bytes << " bytes, cycle " << cycle;
    }
    EXPECT_EQ(s.passes, 200u);
  }
}

// Runs the scrub on `img` for a while, flips one bit at `flip_cycle` (after
// that cycle's slice, as a fault between cycles would), and returns the
// cycle that reported it (0 if none within 3 passes after the flip).
std::uint32_t CycleDetected(std::vector<std::uint8_t> img, std::uint32_t flip_cycle, std::size_t byte, int bit) {
  core::ImageScrubState s{};
  core::StartImageScrub(s, img.data(), static_cast<std::uint32_t>(img.size()), BootCrc(img));
  const std::uint32_t limit = flip_cycle + 3 * core::ImageScrubCyclesPerPass(static_cast<std::uint32_t>(img.size()));
  for (std::uint32_t cycle = 1; cycle <= limit; ++cycle) {
    if (core::ScrubImageSlice(s) == ImageScrubStatus::kCorrupted) {
      EXPECT_EQ(core::ScrubImageSlice(s), ImageScrubStatus::kCorrupted) << "stays corrupted";
      return cycle;
    }
    if (cycle == flip_cycle) img[byte] = static_cast<std::uint8_t>(img[byte] ^ (1u << bit));
  }
  return 0;
}

TEST(ImageScrub, FlippedBitIsReportedWithinTheBound) {
  const std::size_t bytes = 20 * kImageScrubSliceBytes + 300;
  const auto img = RandomImage(bytes, 42);
  const std::uint32_t bound = core::ImageScrubDetectionBoundCycles(static_cast<std::uint32_t>(bytes));
  std::mt19937 rng(1234);
  std::uint32_t slowest = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::uint32_t flip_cycle = 1 + static_cast<std::uint32_t>(rng() % 200);
    // Anywhere: the first trials take the first and last bytes, the CRC
    // field and the bytes on either side of a slice boundary.
    const std::size_t special[] = {0, 13, bytes - 1, kImageScrubSliceBytes - 1, kImageScrubSliceBytes};
    const std::size_t byte = trial < 5 ? special[trial] : static_cast<std::size_t>(rng() % bytes);
    const int bit = static_cast<int>(rng() % 8);
    const std::uint32_t found = CycleDetected(img, flip_cycle, byte, bit);
    ASSERT_NE(found, 0u) << "byte " << byte << " bit " << bit << " flipped after cycle " << flip_cycle;
    ASSERT_GT(found, flip_cycle) << "reported before the flip";
    ASSERT_LE(found - flip_cycle, bound) << "byte " << byte << " flipped after cycle " << flip_cycle;
    if (found - flip_cycle > slowest) slowest = found - flip_cycle;
  }
  // The bound is not loose: a flip just behind the scan waits for the next pass.
  EXPECT_GT(slowest, bound / 2);
}

TEST(ImageScrub, FlipJustBehindTheScanTakesNearlyTwoPasses) {
  const std::size_t bytes = 8 * kImageScrubSliceBytes;
  const auto img = RandomImage(bytes, 9);
  // Cycle 1 scans the first slice; the flip in byte 1000 after it is only
  // seen by the second pass, which ends at cycle 16.
  EXPECT_EQ(CycleDetected(img, 1, 1000, 4), 16u);
  // A flip ahead of the scan is seen by the pass under way.
  EXPECT_EQ(CycleDetected(img, 1, 3 * kImageScrubSliceBytes, 4), 8u);
}

TEST(ImageScrub, CorruptionReportsWhatItFound) {
  auto img = RandomImage(3 * kImageScrubSliceBytes, 5);
  const std::uint32_t boot = BootCrc(img);
  core::ImageScrubState s{};
  core::StartImageScrub(s, img.data(), static_cast<std::uint32_t>(img.size()), boot);
  img[2000] ^= 0x80;
  EXPECT_EQ(core::ScrubImageSlice(s), ImageScrubStatus::kScanning);
  EXPECT_EQ(core::ScrubImageSlice(s), ImageScrubStatus::kScanning);
  EXPECT_EQ(core::ScrubImageSlice(s), ImageScrubStatus::kCorrupted);
  EXPECT_EQ(s.found_crc, core::image::ComputeImageCrc(img.data(), img.size()));
  EXPECT_NE(s.found_crc, boot);
  EXPECT_EQ(s.found_field, boot);
  EXPECT_EQ(s.passes, 0u);
}

TEST(ImageScrub, FlipInTheCrcFieldItselfIsReported) {
  auto img = RandomImage(2 * kImageScrubSliceBytes, 6);
  core::ImageScrubState s{};
  core::StartImageScrub(s, img.data(), static_cast<std::uint32_t>(img.size()), BootCrc(img));
  img[core::image::offset::kCrc + 2] ^= 0x01;  // the computed CRC treats the field as zeros
  EXPECT_EQ(core::ScrubImageSlice(s), ImageScrubStatus::kScanning);
  EXPECT_EQ(core::ScrubImageSlice(s), ImageScrubStatus::kCorrupted);
  EXPECT_NE(s.found_field, s.boot_crc);
}

TEST(ImageScrub, NoImageMeansIdle) {
  core::ImageScrubState s{};
  core::StartImageScrub(s, nullptr, 4096, 0);
  EXPECT_EQ(core::ScrubImageSlice(s), ImageScrubStatus::kIdle);
  const std::vector<std::uint8_t> small(core::image::kHeaderBytes - 1, 0);
  core::StartImageScrub(s, small.data(), static_cast<std::uint32_t>(small.size()), 0);
  EXPECT_EQ(core::ScrubImageSlice(s), ImageScrubStatus::kIdle);
  EXPECT_EQ(s.position, 0u);
}

}  // namespace
