// The 32-bit core's form of the clearance fast path, built on any host: for
// tests of the Cortex-M arithmetic under the host's sanitizers. Same
// contracts as core::EvaluateLinkClearance and core::EvaluateLinkClearanceCulled
// (on a 32-bit core these are the same code). Test-only: compiled into the
// clearance tests, never into the core.
#pragma once

#include <cstdint>

#include "core/clearance/clearance.hpp"
#include "core/clearance/cluster_bounds.hpp"

namespace narrow {

std::int32_t EvaluateLinkClearance(const core::VoxelMapView& map, const core::LinkModel& link, const core::PoseUm& pose,
                                   core::WorkCounter& work);
std::int32_t EvaluateLinkClearance(const core::VoxelMapView& map, const core::LinkModel& link, const core::PoseUm& pose,
                                   core::WorkCounter& work, core::SphereMarks& marks);

std::int32_t EvaluateLinkClearanceCulled(const core::VoxelMapView& map, const core::LinkModel& link,
                                         const core::ClusterBounds& clusters, std::uint32_t link_index,
                                         const core::PoseUm& pose, std::int32_t exact_below_um,
                                         core::WorkCounter& work);
std::int32_t EvaluateLinkClearanceCulled(const core::VoxelMapView& map, const core::LinkModel& link,
                                         const core::ClusterBounds& clusters, std::uint32_t link_index,
                                         const core::PoseUm& pose, std::int32_t exact_below_um, core::WorkCounter& work,
                                         core::SphereMarks& marks);

}  // namespace narrow
