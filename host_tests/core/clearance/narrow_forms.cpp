#include "host_tests/core/clearance/narrow_forms.hpp"

#include "core/clearance/culled_path.hpp"
#include "core/clearance/fast_path.hpp"

namespace narrow {

std::int32_t EvaluateLinkClearance(const core::VoxelMapView& map, const core::LinkModel& link, const core::PoseUm& pose,
                                   core::WorkCounter& work) {
  return core::LinkEntry<false>(map, link, pose, work);
}

std::int32_t EvaluateLinkClearance(const core::VoxelMapView& map, const core::LinkModel& link, const core::PoseUm& pose,
                                   core::WorkCounter& work, core::SphereMarks& marks) {
  return core::LinkEntry<false>(map, link, pose, work, marks);
}

std::int32_t EvaluateLinkClearanceCulled(const core::VoxelMapView& map, const core::LinkModel& link,
                                         const core::ClusterBounds& clusters, std::uint32_t link_index,
                                         const core::PoseUm& pose, std::int32_t exact_below_um,
                                         core::WorkCounter& work) {
  return core::CulledEntry<false>(map, link, clusters, link_index, pose, exact_below_um, work);
}

std::int32_t EvaluateLinkClearanceCulled(const core::VoxelMapView& map, const core::LinkModel& link,
                                         const core::ClusterBounds& clusters, std::uint32_t link_index,
                                         const core::PoseUm& pose, std::int32_t exact_below_um, core::WorkCounter& work,
                                         core::SphereMarks& marks) {
  return core::CulledEntry<false>(map, link, clusters, link_index, pose, exact_below_um, work, marks);
}

}  // namespace narrow
