// Λ and the surface normal over the commanded link's spheres in contact,
// from the voxels at their centres at X_m (method §3.2; docs/slides.md).
//
// Both depend only on the voxel (and the command), and the teeth row puts
// several small spheres in one voxel, so each distinct voxel is read once.
// Every sphere's reads are still counted, so the work budget, and with it
// every decision and every deferral, is what it would be if each sphere read
// its own voxel.
#pragma once

#include <cstdint>

#include "core/clearance/clearance.hpp"
#include "core/filter/slippery_mask.hpp"
#include "core/filter/tangent_slide.hpp"
#include "core/map/voxel_map.hpp"
#include "core/model/sphere_model.hpp"

namespace core {

// The open-addressing table that finds the spheres sharing a voxel: a power
// of two between 16 and 512 slots, at least twice the contacts where it can
// be, and the probes per contact are bounded. A contact whose voxel is not
// found within them counts as a first, which is always correct: it is read
// itself.
inline constexpr std::uint32_t kMinRepeatSlotBits = 4;
inline constexpr std::uint32_t kMaxRepeatSlotBits = 9;
inline constexpr std::uint32_t kRepeatSlots = std::uint32_t{1} << kMaxRepeatSlotBits;
inline constexpr std::uint32_t kMaxRepeatProbes = 16;
// Below this many contacts each is read itself: the table costs more than
// the few repeats save (a dig's slides touch six spheres on average).
inline constexpr std::uint32_t kMinContactsToShare = 16;

struct ContactRepeats {
  std::uint16_t first[kMaxSpheres];      // the first contact in the same voxel (itself when none earlier)
  std::uint16_t copies[kMaxSpheres];     // at a first contact: the contacts in its voxel, itself included
  std::uint8_t mask_reads[kMaxSpheres];  // at a first contact: the reads of its last SlipperyMask
  std::uint16_t slots[kRepeatSlots];     // scratch: contact index + 1, 0 when empty
};

// Fills first[0 .. count) and copies[] for voxels[0 .. count), each contact
// its own first below kMinContactsToShare; counts above kMaxSpheres are cut
// there, as the located list is.
void FindContactRepeats(const VoxelIndex* voxels, std::uint32_t count, ContactRepeats& out);

// Λ: the minimum of each sphere's λ (SlipperyMask) under `command_um`.
// Partial, with work.stopped, when the budget stops it (ForNeighbourhoods).
// `repeats` comes from FindContactRepeats over the same voxels.
LambdaMask ContactLambda(const VoxelMapView& map, const VoxelIndex* voxels, ContactRepeats& repeats,
                         std::uint32_t count, const Vec3Um& command_um, WorkCounter& work);

// The outward surface normal for the tangent rule: the normalised sum of the
// code gradients at the spheres' voxels, one term per sphere. False when
// they are flat or cancel, or when the budget stopped the sum.
bool ContactNormal(const VoxelMapView& map, const VoxelIndex* voxels, const ContactRepeats& repeats,
                   std::uint32_t count, DirectionQ14& normal, WorkCounter& work);

}  // namespace core
