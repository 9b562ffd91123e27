#include "core/filter/contact_voxels.hpp"

namespace core {
namespace {

bool SameVoxel(const VoxelIndex& a, const VoxelIndex& b) { return a.i == b.i && a.j == b.j && a.k == b.k; }

// The table's size in bits: at least twice the contacts, so that few probe,
// and no more, so that a cycle with a few contacts clears a few slots.
std::uint32_t SlotBits(std::uint32_t count) {
  std::uint32_t bits = kMinRepeatSlotBits;
  while (bits < kMaxRepeatSlotBits && (std::uint32_t{1} << bits) < 2 * count) ++bits;  // at most 5 steps
  return bits;
}

// Spreads neighbouring voxels over the slots: an odd multiplier per axis,
// the products xored, and the top bits taken.
std::uint32_t SlotOf(const VoxelIndex& v, std::uint32_t bits) {
  const std::uint32_t h = v.i * 0x9E3779B1U ^ v.j * 0x85EBCA77U ^ v.k * 0xC2B2AE3DU;
  return h >> (32 - bits);
}

}  // namespace

void FindContactRepeats(const VoxelIndex* voxels, std::uint32_t count, ContactRepeats& out) {
  if (count > kMaxSpheres) count = kMaxSpheres;
  for (std::uint32_t c = 0; c < count; ++c) {
    out.first[c] = static_cast<std::uint16_t>(c);
    out.copies[c] = 1;
  }
  if (count < kMinContactsToShare) return;
  const std::uint32_t bits = SlotBits(count);
  const std::uint32_t slots = std::uint32_t{1} << bits;
  for (std::uint32_t s = 0; s < slots; ++s) out.slots[s] = 0;
  for (std::uint32_t c = 0; c < count; ++c) {
    std::uint32_t slot = SlotOf(voxels[c], bits);
    for (std::uint32_t probe = 0; probe < kMaxRepeatProbes; ++probe, slot = (slot + 1) & (slots - 1)) {
      const std::uint16_t held = out.slots[slot];
      if (held == 0) {
        out.slots[slot] = static_cast<std::uint16_t>(c + 1);
        break;
      }
      const std::uint16_t earlier = static_cast<std::uint16_t>(held - 1);
      if (SameVoxel(voxels[earlier], voxels[c])) {
        out.first[c] = earlier;
        ++out.copies[earlier];
        break;
      }
    }
  }
}

LambdaMask ContactLambda(const VoxelMapView& map, const VoxelIndex* voxels, ContactRepeats& repeats,
                         std::uint32_t count, const Vec3Um& command_um, WorkCounter& work) {
  if (count > kMaxSpheres) count = kMaxSpheres;
  LambdaMask lambda{};
  const SlipperyCommand command = PrepareSlippery(command_um);
  ForNeighbourhoods(work, count, kMaxReadsPerSlipperyMask, [&](std::uint32_t c) {
    const std::uint32_t first = repeats.first[c];
    if (first != c) {
      work.voxel_reads += repeats.mask_reads[first];
      return;
    }
    const std::uint32_t before = work.voxel_reads;
    lambda = And(lambda, SlipperyMask(map, voxels[c], command, work));
    repeats.mask_reads[c] = static_cast<std::uint8_t>(work.voxel_reads - before);
  });
  return lambda;
}

bool ContactNormal(const VoxelMapView& map, const VoxelIndex* voxels, const ContactRepeats& repeats,
                   std::uint32_t count, DirectionQ14& normal, WorkCounter& work) {
  if (count > kMaxSpheres) count = kMaxSpheres;
  GradientSum sum;
  ForNeighbourhoods(work, count, kMaxReadsPerCodeGradient, [&](std::uint32_t c) {
    if (repeats.first[c] != c) {
      work.voxel_reads += kMaxReadsPerCodeGradient;
      return;
    }
    sum.Add(CodeGradient(map, voxels[c], work), repeats.copies[c]);
  });
  return !work.stopped && sum.Direction(normal);
}

}  // namespace core
