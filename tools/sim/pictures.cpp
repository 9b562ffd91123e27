// The run's moments and section plane, and the writing of the three
// pictures; each picture is drawn in its own file (side_view.cpp,
// plan_view.cpp, soil_profiles.cpp) from the pieces in picture_scene.hpp and
// picture_sections.hpp.
#include "tools/sim/pictures.hpp"

#include <filesystem>
#include <system_error>

#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/sim/picture_scene.hpp"

namespace tools::sim {

std::vector<PictureMoment> PictureMoments(const RunTrace& trace, std::size_t max_moments) {
  ValidateTrace(trace);
  const std::size_t n = trace.samples.size();
  std::vector<std::size_t> picks;
  for (std::size_t i = 0; i < n; ++i) {
    const bool first = i == 0 || trace.samples[i].phase != trace.samples[i - 1].phase;
    const bool last = i + 1 == n || trace.samples[i].phase != trace.samples[i + 1].phase;
    if (first || last) picks.push_back(i);
  }
  if (max_moments == 0) max_moments = 1;
  if (picks.size() > max_moments) {
    // Keep the first and the last, and evenly spaced ones between.
    std::vector<std::size_t> kept;
    for (std::size_t k = 0; k < max_moments; ++k) {
      const std::size_t idx =
          max_moments == 1 ? 0 : (k * (picks.size() - 1) + (max_moments - 1) / 2) / (max_moments - 1);
      if (kept.empty() || kept.back() != picks[idx]) kept.push_back(picks[idx]);
    }
    picks = kept;
  }
  std::vector<PictureMoment> out;
  for (const std::size_t i : picks) {
    const TraceSample& s = trace.samples[i];
    std::string phase = s.phase < trace.phases.size() && !trace.phases[s.phase].name.empty()
                            ? trace.phases[s.phase].name
                            : "phase " + std::to_string(s.phase);
    // Long phase names are shortened so the time stays readable in the list.
    constexpr std::size_t kMaxPhaseChars = 24;
    if (phase.size() > kMaxPhaseChars) phase = phase.substr(0, kMaxPhaseChars - 2) + "..";
    const bool first = i == 0 || trace.samples[i].phase != trace.samples[i - 1].phase;
    out.push_back({i, phase + (first ? " start" : " end") +
                          ", t = " + picture::Fmt("%.2f", static_cast<double>(i) * trace.period_s) + " s"});
  }
  return out;
}

std::size_t SectionSample(const RunTrace& trace, const SoilModel& soil, const PictureOptions& options) {
  ValidateTrace(trace);
  if (options.section_sample) {
    if (*options.section_sample >= trace.samples.size()) {
      throw ToolError("pictures", "section_sample",
                      "sample " + std::to_string(*options.section_sample) + " but the trace has " +
                          std::to_string(trace.samples.size()));
    }
    return *options.section_sample;
  }
  for (std::size_t i = 0; i < trace.samples.size(); ++i) {
    const Vec3& t = trace.samples[i].teeth_m;
    const std::optional<double> h = soil.InitialZAt(t.x, t.y);
    if (h && t.z < *h) return i;
  }
  for (std::size_t i = 1; i < trace.samples.size(); ++i) {
    if (trace.samples[i].phase != trace.samples[0].phase) return i;
  }
  return 0;
}

std::vector<std::string> WritePictures(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                                       const std::string& out_dir, const PictureOptions& options) {
  ValidateTrace(trace);
  // Render everything first: a failure leaves no partial set behind.
  const std::vector<std::pair<std::string, std::string>> files = {
      {"side_view.svg", SideViewSvg(trace, site, soil, options)},
      {"plan_view.svg", PlanViewSvg(trace, site, soil, options)},
      {"soil_profiles.svg", SoilProfilesSvg(trace, site, soil, options)},
  };
  std::error_code ec;
  std::filesystem::create_directories(out_dir.empty() ? "." : out_dir, ec);
  if (ec) throw ToolError(out_dir, "", "cannot create the output directory: " + ec.message());
  std::vector<std::string> written;
  for (const auto& [name, text] : files) {
    const std::string path =
        (std::filesystem::path(out_dir.empty() ? "." : out_dir) / (options.file_prefix + name)).string();
    WriteFileAtomically(path, text);
    written.push_back(path);
  }
  return written;
}

}  // namespace tools::sim
