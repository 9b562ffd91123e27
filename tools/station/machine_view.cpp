#include "tools/station/machine_view.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/cycle/controller_config.hpp"
#include "core/kinematics/excavator_kinematics.hpp"
#include "core/tables/tables_view.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::station {
namespace {

constexpr double kQ30 = 1073741824.0;
// Larger than any image the tools write (the paper's is ~2 MB): a bound
// before the file is read into memory.
constexpr std::size_t kMaxImageBytes = 512u * 1024u * 1024u;

double Round4(double v) { return std::round(v * 1e4) / 1e4; }

std::vector<std::uint8_t> ReadImage(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw ToolError(path, "", "cannot open the table image");
  const std::streamoff size = in.tellg();
  if (size <= 0 || static_cast<std::uint64_t>(size) > kMaxImageBytes) {
    throw ToolError(path, "", "expected a table image of 1 byte to 512 MiB, found " + std::to_string(size) + " bytes");
  }
  in.seekg(0);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), size);
  if (!in) throw ToolError(path, "", "cannot read the table image");
  return bytes;
}

}  // namespace

MachineView MachineView::Load(const std::string& image_path) {
  const std::vector<std::uint8_t> image = ReadImage(image_path);
  // Parsed from an aligned copy, as the HAL does.
  std::vector<std::uint32_t> aligned(image.size() / 4 + 1, 0);
  std::memcpy(aligned.data(), image.data(), image.size());
  core::TablesView view{};
  core::ImageFault fault{};
  if (core::ParseTablesImage(reinterpret_cast<const std::uint8_t*>(aligned.data()), image.size(), core::kAnyMachine,
                             view, fault) != core::Status::kOk) {
    throw ToolError(image_path, "", std::string("table image refused: ") + core::ImageFaultName(fault));
  }
  if (!view.has_kinematics || view.model.LinkCount() <= core::kLinkBucket) {
    throw ToolError(image_path, "", "the station needs an excavator's image (kinematics and at least 5 links)");
  }
  MachineView m;
  m.machine_id_ = view.info.machine_id;
  m.machine_name_ = view.info.machine_name;
  m.suggested_k_m_ = view.info.suggested_k_um > 0 ? view.info.suggested_k_um * 1e-6 : 0.1;
  m.trace_.params = view.kinematics;
  const core::ControllerConfig defaults = core::DefaultControllerConfig();
  for (std::uint32_t l = 0; l < view.model.LinkCount(); ++l) {
    const core::LinkModel& link = view.model.links[l];
    m.trace_.link_spheres.emplace_back(link.spheres, link.spheres + link.sphere_count);
    m.trace_.link_names.emplace_back(view.link_names[l]);
    m.trace_.link_modes.push_back(l < core::kExcavatorLinkCount ? defaults.link_mode[l] : link.mode);
  }
  return m;
}

nlohmann::json MachineView::ModelJson() const {
  nlohmann::json links = nlohmann::json::array();
  for (std::size_t l = 0; l < trace_.link_spheres.size(); ++l) {
    nlohmann::json spheres = nlohmann::json::array();
    for (const core::SphereUm& s : trace_.link_spheres[l]) {
      spheres.push_back({Round4(s.centre_um.x * 1e-6), Round4(s.centre_um.y * 1e-6), Round4(s.centre_um.z * 1e-6),
                         Round4(s.radius_um * 1e-6)});
    }
    const bool sticky = trace_.link_modes[l] == core::LinkMode::kSticky;
    links.push_back({{"name", trace_.link_names[l]}, {"mode", sticky ? "sticky" : "slippery"}, {"spheres", spheres}});
  }
  return {{"machine", machine_name_}, {"k_m", suggested_k_m_}, {"links", links}};
}

nlohmann::json MachineView::PoseJson(const core::JointAngles& q) const {
  const core::ExcavatorPoses poses = core::ForwardKinematics(trace_.params, q);
  nlohmann::json links = nlohmann::json::array();
  for (std::size_t l = 0; l < trace_.link_spheres.size(); ++l) {
    // Links past the excavator's five (attachments) ride on the bucket.
    const std::size_t posed = l < core::kExcavatorLinkCount ? l : std::size_t{core::kLinkBucket};
    const core::PoseUm& p = poses.link[posed];
    const std::int32_t t[3] = {p.translation_um.x, p.translation_um.y, p.translation_um.z};
    nlohmann::json m = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m.push_back(Round4(p.rotation.m[r][c] / kQ30));
      m.push_back(Round4(t[r] * 1e-6));
    }
    links.push_back(m);
  }
  return {
      {"L", links},
      {"teeth", {Round4(poses.teeth_um.x * 1e-6), Round4(poses.teeth_um.y * 1e-6), Round4(poses.teeth_um.z * 1e-6)}}};
}

}  // namespace tools::station
