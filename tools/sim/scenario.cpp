#include "tools/sim/scenario.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include "core/clearance/self_clearance.hpp"
#include "core/fixed/angle.hpp"
#include "core/tables/image_format.hpp"
#include "hal/common/run_script.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/common/vec3.hpp"

namespace tools::sim {
namespace {

constexpr double kTurn = 4294967296.0;

std::int32_t DegreesToBinary(double deg) {
  double wrapped = std::remainder(deg, 360.0);
  return static_cast<std::int32_t>(static_cast<std::int64_t>(std::llround(wrapped / 360.0 * kTurn)));
}

std::int16_t Axis(double v) {
  return static_cast<std::int16_t>(std::lround(std::clamp(v, -1.0, 1.0) * core::kStickFull));
}

// Rodrigues rotation of v about a unit axis.
Vec3 RotateAbout(const Vec3& v, const Vec3& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + Cross(axis, v) * s + axis * (Dot(axis, v) * (1 - c));
}

// "plant": {"fault": {"kind", "joint", "from_s", "jump_deg" | "drift_deg_per_s"}}.
void LoadPlantFault(const JsonReader& f, PlantSettings& plant) {
  f.RequireKeys({"kind", "joint", "from_s", "jump_deg", "drift_deg_per_s"});
  const std::string kind = f.String("kind");
  const std::string joint = f.String("joint");
  const char* const joints[] = {"swing", "boom", "stick", "bucket"};
  plant.fault_joint = -1;
  for (int j = 0; j < 4; ++j) {
    if (joint == joints[j]) plant.fault_joint = j;
  }
  if (plant.fault_joint < 0) {
    f.Fail("joint", "expected \"swing\", \"boom\", \"stick\" or \"bucket\", found \"" + joint + "\"");
  }
  plant.fault_from_s = f.Number("from_s", 0, 3600);
  const bool jump = kind == "encoder_jump", drift = kind == "encoder_drift";
  if (jump)
    plant.fault = hal::PlantFaultKind::kEncoderJump;
  else if (drift)
    plant.fault = hal::PlantFaultKind::kEncoderDrift;
  else if (kind == "encoder_stuck")
    plant.fault = hal::PlantFaultKind::kEncoderStuck;
  else if (kind == "joint_seized")
    plant.fault = hal::PlantFaultKind::kJointSeized;
  else {
    f.Fail("kind", "expected \"encoder_jump\", \"encoder_stuck\", \"encoder_drift\" or \"joint_seized\", found \"" +
                       kind + "\"");
  }
  if (jump != f.Has("jump_deg")) f.Fail("jump_deg", jump ? "required for an encoder_jump" : "only for an encoder_jump");
  if (drift != f.Has("drift_deg_per_s")) {
    f.Fail("drift_deg_per_s", drift ? "required for an encoder_drift" : "only for an encoder_drift");
  }
  if (jump) plant.fault_magnitude_deg = f.Number("jump_deg", -90, 90);
  if (drift) plant.fault_magnitude_deg = f.Number("drift_deg_per_s", -90, 90);
}

// "link_fault": the names of hal::ScriptLinkFault.
hal::ScriptLinkFault ParseLinkFault(const JsonReader& ph) {
  static constexpr const char* kNames[] = {"none",       "corrupt",      "repeat",    "masquerade",
                                           "misaddress", "old_sequence", "insertion", "delayed"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == hal::kScriptLinkFaultMax + 1);
  const std::string name = ph.StringOr("link_fault", "none");
  for (std::uint8_t i = 0; i <= hal::kScriptLinkFaultMax; ++i) {
    if (name == kNames[i]) return static_cast<hal::ScriptLinkFault>(i);
  }
  ph.Fail("link_fault",
          "expected none, corrupt, repeat, masquerade, misaddress, old_sequence, insertion or delayed, found \"" +
              name + "\"");
}

void LoadLink(const JsonReader& l, LinkSettings& link) {
  l.RequireKeys({"station_id", "timeout_ms", "max_delay_ms", "source"});
  const std::string source = l.StringOr("source", "script");
  if (source == "live") {
    link.source = hal::RunOperatorSource::kLive;
  } else if (source != "script") {
    l.Fail("source", "expected \"script\" (the phases' operator) or \"live\" (frames from a live station), found \"" +
                         source + "\"");
  }
  link.station_id = static_cast<std::uint32_t>(l.IntegerOr("station_id", link.station_id, 1, 0xFFFFFFFFll));
  link.timeout_s = l.NumberOr("timeout_ms", 200, 20, 5000) / 1000.0;
  link.max_delay_s = l.NumberOr("max_delay_ms", 50, 1, link.timeout_s * 1000.0) / 1000.0;
}

}  // namespace

hal::RunSlideRule ParseSlideRule(const std::string& name, const std::string& where, const std::string& key) {
  if (name == "paper") return hal::RunSlideRule::kPaperMask;
  if (name == "tangent") return hal::RunSlideRule::kMaskThenTangent;
  throw ToolError(
      where, key,
      "expected \"paper\" (method §3.2's Λ only) or \"tangent\" (Λ, then the tangent slide), found \"" + name + "\"");
}

namespace {

// The machine's links by name, in link order (docs/machine-format.md: every
// machine has these five; tools/machine's kLinkNames).
constexpr const char* kMachineLinkNames[] = {"tracks", "house", "boom", "stick", "bucket"};

std::uint32_t MachineLink(const JsonReader& pair, std::size_t at) {
  const JsonReader item = pair.At(at);
  if (!item.node().is_string()) {
    throw ToolError(item.file(), item.path(),
                    "expected a link name: \"tracks\", \"house\", \"boom\", \"stick\" or \"bucket\"");
  }
  const std::string name = item.node().get<std::string>();
  for (std::uint32_t l = 0; l < std::size(kMachineLinkNames); ++l) {
    if (name == kMachineLinkNames[l]) return l;
  }
  throw ToolError(item.file(), item.path(),
                  "no link \"" + name + "\" on the machine: expected tracks, house, boom, stick or bucket");
}

// "self_collision": [["bucket", "house"], ...]: the pair mask of the run script's byte 84.
std::uint32_t SelfCollisionPairs(const JsonReader& list) {
  std::uint32_t mask = 0;
  for (std::size_t i = 0; i < list.Size(); ++i) {
    const JsonReader pair = list.At(i);
    if (!pair.node().is_array() || pair.Size() != 2) {
      throw ToolError(pair.file(), pair.path(), "expected a pair of link names, for example [\"bucket\", \"house\"]");
    }
    const std::uint32_t a = MachineLink(pair, 0), b = MachineLink(pair, 1);
    if (a == b) throw ToolError(pair.file(), pair.path(), "expected two different links, found one link twice");
    mask |= core::LinkPairBit(a < b ? a : b, a < b ? b : a);
  }
  return mask;
}

}  // namespace

Scenario LoadScenario(const std::string& path) {
  const nlohmann::json doc = JsonReader::ParseFile(path);
  const JsonReader r(doc, path, "");
  r.RequireKeys({"name", "description", "period_ms", "k_m", "initial_joints_deg", "plant", "operator_error", "phases",
                 "slide", "min_target_removed", "link", "approach_band_m", "warning_band_m", "self_collision",
                 "cycle_work_budget", "curl_in_contact"});
  Scenario s;
  s.path = path;
  s.name = r.String("name");
  s.description = r.StringOr("description", "");
  s.period_s = r.NumberOr("period_ms", 10, 1, 100) / 1000.0;
  s.k_m = r.NumberOr("k_m", 0, 0, 2);
  s.approach_band_m = r.NumberOr("approach_band_m", 0, 0, 2);
  s.warning_band_m = r.NumberOr("warning_band_m", 0, 0, 2);
  s.curl_in_contact = r.BoolOr("curl_in_contact", false);
  s.cycle_work_budget =
      static_cast<std::uint32_t>(r.IntegerOr("cycle_work_budget", 0, 0, std::int64_t{hal::kMaxRunWorkBudget}));
  if (r.Has("self_collision")) s.self_collision_pairs = SelfCollisionPairs(r.Array("self_collision"));
  s.min_target_fraction = r.NumberOr("min_target_removed", 0, 0, 1);
  if (r.Has("slide")) s.slide = ParseSlideRule(r.String("slide"), path, "slide");
  if (r.Has("initial_joints_deg")) {
    const JsonReader j = r.Object("initial_joints_deg");
    j.RequireKeys({"swing", "boom", "stick", "bucket"});
    s.initial_joints_deg[0] = j.Number("swing", -180, 180);
    s.initial_joints_deg[1] = j.Number("boom", -180, 180);
    s.initial_joints_deg[2] = j.Number("stick", -180, 180);
    s.initial_joints_deg[3] = j.Number("bucket", -180, 180);
  }
  if (r.Has("plant")) {
    const JsonReader p = r.Object("plant");
    p.RequireKeys({"lag_ms", "encoder_bits", "noise_deg", "noise_seed", "fault"});
    s.plant.lag_s = p.NumberOr("lag_ms", 50, 0, 2000) / 1000.0;
    s.plant.encoder_bits = static_cast<int>(p.IntegerOr("encoder_bits", 20, 8, 32));
    s.plant.noise_deg = p.NumberOr("noise_deg", 0, 0, 5);
    s.plant.noise_seed = static_cast<std::uint32_t>(p.IntegerOr("noise_seed", 1, 0, 0xFFFFFFFFll));
    if (p.Has("fault")) LoadPlantFault(p.Object("fault"), s.plant);
  }
  if (r.Has("link")) LoadLink(r.Object("link"), s.link);
  if (s.link.timeout_s < 2 * s.period_s)
    r.Fail("link", "timeout_ms shorter than two periods: one late frame would stop the machine");
  if (r.Has("operator_error")) {
    const JsonReader e = r.Object("operator_error");
    e.RequireKeys({"direction_deg", "magnitude", "hold_ms", "seed"});
    s.error.direction_deg = e.NumberOr("direction_deg", 0, 0, 90);
    s.error.magnitude = e.NumberOr("magnitude", 0, 0, 1);
    s.error.hold_s = e.NumberOr("hold_ms", 500, 10, 60000) / 1000.0;
    s.error.seed = static_cast<std::uint64_t>(e.IntegerOr("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  }
  const JsonReader phases = r.Array("phases");
  if (phases.Size() == 0) phases.Fail("expected at least one phase, found none");
  for (std::size_t i = 0; i < phases.Size(); ++i) {
    const JsonReader ph = phases.At(i);
    ph.RequireKeys({"name", "duration_s", "reach", "swing", "lift", "curl", "acknowledge", "link_lost", "link_fault"});
    Phase p;
    p.name = ph.String("name");
    p.duration_s = ph.Number("duration_s", 0.01, 3600);
    p.reach = ph.NumberOr("reach", 0, -1, 1);
    p.swing = ph.NumberOr("swing", 0, -1, 1);
    p.lift = ph.NumberOr("lift", 0, -1, 1);
    p.curl = ph.NumberOr("curl", 0, -1, 1);
    p.acknowledge = ph.BoolOr("acknowledge", false);
    p.link_lost = ph.BoolOr("link_lost", false);
    p.link_fault = ParseLinkFault(ph);
    s.phases.push_back(p);
  }
  return s;
}

namespace {

// Header bytes 57..63 (hal/common/run_script.hpp): kind and joint, first
// cycle (u24), magnitude (i24, 256 counts per unit: the jump, or the drift
// per cycle).
void WritePlantFault(const Scenario& s, std::uint8_t* h) {
  const PlantSettings& p = s.plant;
  if (p.fault == hal::PlantFaultKind::kNone) return;
  const auto from = static_cast<std::uint32_t>(std::llround(p.fault_from_s / s.period_s));  // <= 3.6e6
  const double per_cycle_deg =
      p.fault == hal::PlantFaultKind::kEncoderDrift ? p.fault_magnitude_deg * s.period_s : p.fault_magnitude_deg;
  const auto units = static_cast<std::int32_t>(std::llround(per_cycle_deg / 360.0 * kTurn / 256.0));  // |.| <= 2^22
  const auto u = static_cast<std::uint32_t>(units);
  h[57] = static_cast<std::uint8_t>(static_cast<unsigned>(p.fault) | static_cast<unsigned>(p.fault_joint) << 4);
  for (int b = 0; b < 3; ++b) {
    h[58 + b] = static_cast<std::uint8_t>(from >> (8 * b));
    h[61 + b] = static_cast<std::uint8_t>(u >> (8 * b));
  }
}

// The phases laid end to end: each at least one cycle, 10^7 cycles at most.
void LayOutPhases(const Scenario& s, CompiledScript& out) {
  std::uint64_t cycles = 0;
  for (const Phase& p : s.phases) {
    PhaseInfo info{p.name, static_cast<std::size_t>(cycles),
                   static_cast<std::size_t>(std::llround(p.duration_s / s.period_s))};
    if (info.cycle_count == 0) info.cycle_count = 1;
    cycles += info.cycle_count;
    out.phases.push_back(info);
  }
  if (cycles > 10'000'000) throw ToolError(s.path, "phases", "scenario longer than 10^7 cycles");
  out.cycle_count = static_cast<std::uint32_t>(cycles);
}

// The header (hal/common/run_script.hpp): timing, initial joints, plant, k,
// machine and slide rule, then the plant fault.
void WriteScriptHeader(const Scenario& s, std::uint32_t cycle_count, std::uint32_t machine_id, std::int32_t k_um,
                       std::uint8_t* h) {
  using core::image::WriteI32;
  using core::image::WriteU16;
  using core::image::WriteU32;
  WriteU32(h + 0, hal::kRunScriptMagic);
  WriteU16(h + 4, hal::kRunScriptVersion);
  WriteU32(h + 8, cycle_count);
  WriteU32(h + 12, static_cast<std::uint32_t>(std::llround(s.period_s * 1e6)));
  for (int j = 0; j < 4; ++j) WriteI32(h + 16 + 4 * j, DegreesToBinary(s.initial_joints_deg[j]));
  WriteU32(h + 32, static_cast<std::uint32_t>(std::llround(s.plant.lag_s * 1e6)));
  WriteI32(h + 36, s.plant.encoder_bits >= 32 ? 1 : static_cast<std::int32_t>(1u << (32 - s.plant.encoder_bits)));
  WriteI32(h + 40, static_cast<std::int32_t>(std::llround(s.plant.noise_deg / 360.0 * kTurn)));
  WriteU32(h + 44, s.plant.noise_seed);
  // k: the command line's, else the scenario's (0: the image's suggestion).
  WriteI32(h + 48, k_um > 0 ? k_um : static_cast<std::int32_t>(std::llround(s.k_m * 1e6)));
  WriteU32(h + 52, machine_id);
  h[56] = static_cast<std::uint8_t>(s.slide);
  WritePlantFault(s, h);
  WriteU32(h + 64, s.link.station_id);
  WriteU32(h + 68, static_cast<std::uint32_t>(std::llround(s.link.timeout_s * 1e6)));
  WriteU32(h + 72, static_cast<std::uint32_t>(std::llround(s.link.max_delay_s * 1e6)));
  h[76] = static_cast<std::uint8_t>(s.link.source);
  WriteI32(h + 80, static_cast<std::int32_t>(std::llround(s.approach_band_m * 1e6)));
  WriteU32(h + 88, static_cast<std::uint32_t>(std::llround(s.warning_band_m * 1e6)));
  WriteU32(h + 92, s.cycle_work_budget);
  h[77] = s.curl_in_contact ? 1 : 0;
  WriteU32(h + 84, s.self_collision_pairs);
}

// One command per cycle, from the first command byte c on. The operator's
// error: a fresh direction and magnitude error every hold_s.
void WriteOperatorCommands(const Scenario& s, const std::vector<PhaseInfo>& phases, std::uint64_t seed_override,
                           std::uint8_t* c) {
  using core::image::WriteU16;
  std::mt19937_64 rng(seed_override != 0 ? seed_override : s.error.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto hold_cycles = static_cast<std::uint64_t>(std::max(1.0, std::round(s.error.hold_s / s.period_s)));
  Vec3 axis{0, 0, 1};
  double angle = 0, gain = 1;
  std::uint64_t cycle = 0;
  for (const PhaseInfo& info : phases) {
    const Phase& p = s.phases[static_cast<std::size_t>(&info - phases.data())];
    for (std::size_t i = 0; i < info.cycle_count; ++i, ++cycle, c += hal::kRunScriptCommandBytes) {
      if (cycle % hold_cycles == 0 && (s.error.direction_deg > 0 || s.error.magnitude > 0)) {
        // Uniform random axis by rejection; uniform angle and gain.
        do {
          axis = {unit(rng), unit(rng), unit(rng)};
        } while (Norm(axis) > 1.0 || Norm(axis) < 1e-3);
        axis = Normalized(axis);
        angle = unit(rng) * s.error.direction_deg * std::numbers::pi / 180.0;
        gain = 1.0 + unit(rng) * s.error.magnitude;
      }
      // The error acts on the translation components (reach, swing, lift).
      Vec3 v = RotateAbout({p.reach, p.swing, p.lift}, axis, angle) * gain;
      WriteU16(c + 0, static_cast<std::uint16_t>(Axis(v.x)));
      WriteU16(c + 2, static_cast<std::uint16_t>(Axis(v.y)));
      WriteU16(c + 4, static_cast<std::uint16_t>(Axis(v.z)));
      WriteU16(c + 6, static_cast<std::uint16_t>(Axis(p.curl * gain)));
      c[8] = static_cast<std::uint8_t>((p.acknowledge ? 1 : 0) | (p.link_lost ? 2 : 0) |
                                       static_cast<unsigned>(p.link_fault) << 2);
    }
  }
}

}  // namespace

CompiledScript CompileRunScript(const Scenario& s, std::uint32_t machine_id, std::int32_t k_um,
                                std::uint64_t seed_override) {
  CompiledScript out;
  LayOutPhases(s, out);
  out.bytes.assign(hal::kRunScriptHeaderBytes + std::uint64_t{out.cycle_count} * hal::kRunScriptCommandBytes, 0);
  std::uint8_t* h = out.bytes.data();
  WriteScriptHeader(s, out.cycle_count, machine_id, k_um, h);
  WriteOperatorCommands(s, out.phases, seed_override, h + hal::kRunScriptHeaderBytes);
  return out;
}

}  // namespace tools::sim
