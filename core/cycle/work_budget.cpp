#include "core/cycle/work_budget.hpp"

#include "core/clearance/clearance.hpp"
#include "core/clearance/cluster_bounds.hpp"
#include "core/cycle/controller_config.hpp"
#include "core/filter/approach_band.hpp"
#include "core/filter/slippery_mask.hpp"
#include "core/kinematics/excavator_params.hpp"

namespace core {

std::uint32_t MinCycleWorkBudget(const ManipulatorModel& model) {
  // Model sizes are bounded by the image's validation (N <= 2048), so each
  // product stays far below 2^32.
  const std::uint32_t bucket = model.link_count > kLinkBucket ? model.links[kLinkBucket].sphere_count : 0;
  const std::uint32_t clusters = ClusterCount(model);
  // Only the bucket's spheres look up bricks (ClearanceEvaluator::LinkMap).
  const std::uint32_t bricks = bucket * kWorkPerBrickRead;
  const std::uint32_t pass = (model.TotalSpheres() + clusters) * kWorkPerSphereRead + bricks + kWorkPerPose;
  const std::uint32_t lambda = kMaxReadsPerSlipperyMask * bucket * kWorkPerNeighbourRead;
  const std::uint32_t band_faces = MaxVoxelReadsPerApproachBand(bucket) - bucket;
  const std::uint32_t band = (bucket + clusters) * kWorkPerSphereRead + bricks + band_faces * kWorkPerNeighbourRead;
  const std::uint32_t larger = pass > lambda ? pass : lambda;
  return larger > band ? larger : band;
}

std::uint32_t CycleWorkBudget(const ControllerConfig& config, const ManipulatorModel& model) {
  const std::uint32_t configured = config.cycle_work_budget == 0 ? kDefaultCycleWorkBudget : config.cycle_work_budget;
  const std::uint32_t least = MinCycleWorkBudget(model);
  return configured > least ? configured : least;
}

}  // namespace core
