#include "tools/sim/runner.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "core/clearance/self_clearance.hpp"
#include "core/cycle/telemetry_codec.hpp"
#include "core/cycle/warning_zones.hpp"
#include "core/kinematics/excavator_kinematics.hpp"
#include "core/tables/tables_view.hpp"
#include "firmware/controller_loop.hpp"
#include "hal/host/host_backend.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::sim {
namespace {

constexpr double kRadPerBinary = 2.0 * 3.14159265358979323846 / 4294967296.0;
constexpr double kDegPerBinary = 360.0 / 4294967296.0;

Vec3 ToMetres(const core::Vec3Um& v) { return {v.x * 1e-6, v.y * 1e-6, v.z * 1e-6}; }

// The parser's verdict on the image. A refused image is not an error of the
// tool: the run goes ahead and shows the controller refusing it.
struct TablesVerdict {
  bool valid = false;
  std::string refusal;  // the fault's name when refused
};

// The sphere model and kinematics of the image, for the trace (drawing,
// exact clearances). Parsed from an aligned copy, as the HAL does.
TablesVerdict DescribeImage(const std::vector<std::uint8_t>& image, RunTrace& trace) {
  std::vector<std::uint32_t> aligned((image.size() + 3) / 4 + 1, 0);
  if (!image.empty()) std::memcpy(aligned.data(), image.data(), image.size());
  core::TablesView view{};
  core::ImageFault fault{};
  if (core::ParseTablesImage(reinterpret_cast<const std::uint8_t*>(aligned.data()), image.size(), core::kAnyMachine,
                             view, fault) != core::Status::kOk) {
    return {false, core::ImageFaultName(fault)};
  }
  trace.params = view.kinematics;
  trace.voxel_m = view.map.geometry().voxel_um * 1e-6;
  trace.code_step_m = view.map.geometry().code_step_um * 1e-6;
  trace.sphere_beta_m = view.info.sphere_beta_um * 1e-6;
  const core::ControllerConfig defaults = core::DefaultControllerConfig();
  for (std::uint32_t l = 0; l < view.model.link_count; ++l) {
    const core::LinkModel& link = view.model.links[l];
    trace.link_spheres.emplace_back(link.spheres, link.spheres + link.sphere_count);
    trace.link_names.emplace_back(view.link_names[l]);
    trace.link_modes.push_back(l < core::kExcavatorLinkCount ? defaults.link_mode[l] : link.mode);
  }
  return {true, ""};
}

}  // namespace

RunResult RunSimulation(const RunInputs& in) {
  RunResult result;
  RunTrace& trace = result.trace;
  trace.scenario_name = in.scenario_name;
  trace.period_s = in.period_s;
  trace.phases = in.script.phases;
  const TablesVerdict verdict = DescribeImage(in.image, trace);
  result.tables_valid = verdict.valid;
  result.tables_error = verdict.refusal;

  hal::host::HostRun run;
  run.table_image = in.image;
  run.run_script = in.script.bytes;
  run.expected_machine_id = in.expected_machine_id;
  run.k_override_um = in.k_override_um;
  run.operator_transport = in.transport;
  run.real_time = in.real_time;
  run.stop_requested = in.stop;
  std::size_t phase = 0;
  run.on_cycle = [&](const core::TelemetryRecord& t, const core::JointAngles& actual) {
    TraceSample s;
    s.telemetry = t;
    s.actual = actual;
    if (result.tables_valid) {
      const core::ExcavatorPoses fk = core::ForwardKinematics(trace.params, actual);
      s.teeth_m = ToMetres(fk.teeth_um);
      s.attitude_rad = fk.attitude.raw * kRadPerBinary;
    }
    while (phase + 1 < trace.phases.size() && t.cycle >= trace.phases[phase + 1].first_cycle) ++phase;
    s.phase = phase;
    trace.samples.push_back(s);
    if (in.on_telemetry) in.on_telemetry(t);
    if (in.collect_tlm) {
      std::uint8_t bytes[core::kTelemetryBytes];
      char hex[2 * core::kTelemetryBytes + 1];
      core::EncodeTelemetry(t, bytes);
      core::TelemetryToHex(bytes, hex);
      result.tlm_lines.push_back(std::string("TLM ") + hex);
    }
  };
  run.on_log = [&](const std::string& line) { trace.log.push_back(line); };
  run.on_zone_line = [&](const std::string& line) {
    trace.zone_lines.push_back(line);
    if (in.collect_tlm) result.tlm_lines.push_back(line);  // in the board's order: after the cycle's TLM
  };
  if (hal::host::Configure(run) != core::Status::kOk) throw ToolError("run script", "", hal::host::ConfigureError());
  trace.samples.reserve(in.script.cycle_count);
  result.controller_exit = firmware::RunController();
  trace.k_m = hal::host::EffectiveConfig().k_um * 1e-6;
  trace.approach_band_m = hal::host::EffectiveConfig().approach_band_um * 1e-6;
  trace.warning_band_m = hal::host::EffectiveConfig().warning_band_um * 1e-6;
  if (!result.tables_valid) {
    // Fall back to what the controller itself said.
    for (const auto& line : trace.log) {
      if (line.rfind("TABLES REJECTED: ", 0) == 0) result.tables_error = line.substr(17);
    }
  } else {
    for (const auto& line : trace.log) {
      if (line.rfind("TABLES REJECTED: ", 0) == 0) {
        result.tables_valid = false;
        result.tables_error = line.substr(17);
      }
    }
  }
  return result;
}

namespace {

// A CSV field (RFC 4180): quoted, with quotes doubled, when it holds a comma,
// a quote or a line break, so a phase name cannot shift the columns.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

// "bucket/house" for a self pair's triangular index, "" for none.
std::string SelfPairText(std::uint8_t index) {
  static const char* const kNames[core::kMaxLinks] = {"tracks", "house",  "boom",   "stick",
                                                      "bucket", "link 5", "link 6", "link 7"};
  if (index >= core::kMaxLinkPairs) return "";
  const core::LinkPair pair = core::LinkPairAt(index);
  return std::string(kNames[pair.b]) + "/" + kNames[pair.a];
}

}  // namespace

void WriteCycleCsv(const RunTrace& trace, const std::string& path) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o << "cycle,time_s,phase";
  const char* joints[4] = {"swing", "boom", "stick", "bucket"};
  for (const char* j : joints) o << ",measured_" << j << "_deg";
  for (const char* j : joints) o << ",setpoint_" << j << "_deg";
  o << ",cmd_reach,cmd_swing,cmd_lift,cmd_curl";
  o << ",commanded_x_mm,commanded_y_mm,commanded_z_mm,filtered_x_mm,filtered_y_mm,filtered_z_mm";
  for (const auto& name : trace.link_names) o << ",clearance_" << name << "_mm";
  o << ",clearance_min_mm,mode,lambda_x,lambda_y,lambda_z,status,fault,voxel_reads,contact_spheres,clearance_passes";
  o << ",teeth_x_m,teeth_y_m,teeth_z_m";
  o << ",link_state,link_age_ms,link_sequence,link_good,link_corruption,link_repetition,link_loss,link_wrong_order"
       ",link_insertion,link_delay,link_masquerade,link_addressing";
  for (const auto& name : trace.link_names) o << ",zone_" << CsvField(name);
  o << ",self_clearance_mm,self_pair\n";  // empty with no self-collision pair
  for (const TraceSample& s : trace.samples) {
    const core::TelemetryRecord& t = s.telemetry;
    o.precision(3);
    o << t.cycle << ',' << static_cast<double>(t.time_us) * 1e-6 << ','
      << CsvField(s.phase < trace.phases.size() ? trace.phases[s.phase].name : "");
    o.precision(4);
    for (const auto& q : t.measured.q) o << ',' << q.raw * kDegPerBinary;
    for (const auto& q : t.setpoint.q) o << ',' << q.raw * kDegPerBinary;
    o << ',' << t.command.reach << ',' << t.command.swing << ',' << t.command.lift << ',' << t.command.curl;
    o.precision(3);
    for (const core::Vec3Um* v : {&t.commanded_um, &t.filtered_um}) {
      o << ',' << v->x * 1e-3 << ',' << v->y * 1e-3 << ',' << v->z * 1e-3;
    }
    for (std::size_t l = 0; l < trace.link_names.size(); ++l) o << ',' << t.link_clearance_um[l] * 1e-3;
    o << ',' << t.manipulator_clearance_um * 1e-3 << ',' << core::FilterOutcomeName(t.outcome) << ',' << t.lambda.x
      << ',' << t.lambda.y << ',' << t.lambda.z << ',' << core::CycleStatusName(t.status) << ','
      << core::FaultCodeName(t.fault) << ',' << t.voxel_reads << ',' << t.contact_spheres << ','
      << unsigned{t.clearance_passes};
    o.precision(4);
    o << ',' << s.teeth_m.x << ',' << s.teeth_m.y << ',' << s.teeth_m.z;
    const core::link::LinkReport& l = t.link;
    o << ',' << core::link::LinkStateName(l.state) << ',';
    if (l.last_good_age_us != 0xFFFFFFFFu) o << l.last_good_age_us / 1000;  // empty before any good frame
    o << ',' << l.last_sequence;
    for (const std::uint32_t n :
         {l.counters.good, l.counters.corruption, l.counters.repetition, l.counters.loss, l.counters.wrong_order,
          l.counters.insertion, l.counters.delay, l.counters.masquerade, l.counters.addressing}) {
      o << ',' << n;
    }
    for (std::size_t z = 0; z < trace.link_names.size(); ++z) {
      o << ',' << core::ZoneName(core::LinkZone(t.link_zones, static_cast<std::uint32_t>(z)));
    }
    o.precision(3);
    const std::string pair = SelfPairText(t.self_pair);
    o << ',';
    if (!pair.empty()) o << t.self_clearance_um * 1e-3;
    o << ',' << pair << '\n';
  }
  WriteFileAtomically(path, o.str());
}

}  // namespace tools::sim
