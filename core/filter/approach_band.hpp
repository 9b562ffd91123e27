// Fractional λ (the paper's future work, method §5): in a band of width b
// above k the commanded link slows as it approaches an obstacle. Each
// commanded component that points towards an obstacle, judged as Λ is from
// the voxels at the link's spheres within k + b, is scaled by
//   s = (d − k) / b,   d = the commanded link's clearance at X_m,
// from 1 at the top of the band down to 0 at k. Components that move away
// or along the surface keep their speed, so the operator can always back
// out (MoveIt Servo scales the whole command, and its users cannot).
//
// Never an increase: each component is multiplied by 1 or by s in [0, 1],
// rounded towards zero, so |ΔX'_i| <= |ΔX_i| and the sign is kept. It runs
// before the filter, whose checks are unchanged, so the sticky and slippery
// guarantees hold exactly as without it. Below k the slippery and sticky
// rules act alone; b = 0 is today's behaviour.
#pragma once

#include <cstdint>

#include "core/clearance/evaluator.hpp"
#include "core/filter/filter.hpp"

namespace core {

// The widest band the configuration takes (ValidateControllerConfig).
inline constexpr std::int32_t kMaxApproachBandUm = 2000000;  // 2 m
// s in thousandths, as telemetry reports it: 1000 is not slowed.
inline constexpr std::uint16_t kApproachScaleFull = 1000;

struct ApproachResult {
  Vec3Um command_um;    // the command after the band
  std::uint16_t scale;  // s in thousandths (kApproachScaleFull: nothing slowed)
  LambdaMask towards;   // false: the component points towards an obstacle and was scaled
};

// Voxel reads of one call: one per sphere of the commanded link, and four
// per sphere within the band (its voxel and three faces).
constexpr std::uint32_t MaxVoxelReadsPerApproachBand(std::uint32_t commanded_link_spheres) {
  return 5 * commanded_link_spheres;
}

// The band on `command_um` at X_m (`current`), for the commanded link of
// `settings`. band_um <= 0, a zero command, or the link at or below k, or at
// or above k + b: the command unchanged. When work.work_limit stops it
// (work.stopped) the result is partial and the caller defers.
ApproachResult SlowTowardsObstacles(ClearanceEvaluator& clearance, const PoseUm* current, const Vec3Um& command_um,
                                    const FilterSettings& settings, std::int32_t band_um, FilterWorkspace& ws,
                                    WorkCounter& work);

}  // namespace core
