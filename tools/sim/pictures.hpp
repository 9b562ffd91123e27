// SVG pictures of a run (docs/simulation.md,
// "Pictures"), viewable in a browser, self-contained, each with a title,
// axes in metres and a legend:
//  - side_view.svg: a vertical section in the arm plane at the start of the
//    dig: stencil solid, other obstacles and the target volume (sampled), the
//    initial and final soil profile, the teeth path, and the sphere sections
//    at chosen moments (each moment in its own arm plane);
//  - plan_view.svg: obstacle footprints, the cut depth map, the teeth path,
//    the machine's spheres at the first moment and the bucket's at every
//    moment, and the section line;
//  - soil_profiles.svg: the soil before and after, along the arm plane and
//    across it through the deepest cut, with the stencil.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tools/sim/run_trace.hpp"
#include "tools/sim/soil.hpp"
#include "tools/site/site.hpp"

namespace tools::sim {

struct PictureOptions {
  std::string file_prefix;      // prepended to each file name, e.g. "corner_"
  std::size_t max_moments = 8;  // machine snapshots drawn
  double section_step_m = 0;    // obstacle sampling step in sections; 0: about 300 steps across
  // The sample whose arm heading defines the side view's plane. Default: the
  // first sample with the teeth below the initial ground, else the first
  // sample of the second phase, else the first sample.
  std::optional<std::size_t> section_sample;
};

// One snapshot of the machine.
struct PictureMoment {
  std::size_t sample = 0;
  std::string label;  // e.g. "wall start, t = 1.20 s"
};

// The start and end sample of each phase (phases from the samples' phase
// index), at most max_moments, in time order.
std::vector<PictureMoment> PictureMoments(const RunTrace& trace, std::size_t max_moments);
std::size_t SectionSample(const RunTrace& trace, const SoilModel& soil, const PictureOptions& options);

// The file texts. Throw ToolError for an invalid or empty trace.
std::string SideViewSvg(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                        const PictureOptions& options = {});
std::string PlanViewSvg(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                        const PictureOptions& options = {});
std::string SoilProfilesSvg(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                            const PictureOptions& options = {});

// Writes the three files into out_dir (created if missing), each atomically;
// returns their paths. Throws ToolError naming the file on failure.
std::vector<std::string> WritePictures(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                                       const std::string& out_dir, const PictureOptions& options = {});

}  // namespace tools::sim
