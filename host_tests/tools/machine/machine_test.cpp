// Machine descriptions: the reference excavator (sphere budget, coverage, β,
// kinematics) and located errors for bad descriptions.
#include "tools/machine/machine_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "core/tables/tables_view.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/tables/image_writer.hpp"

namespace tools::machine {
namespace {

const std::string kDir = std::string(STICKSLIP_SOURCE_DIR) + "/tools/reference/machines";
const std::string kReference = kDir + "/excavator-20t.json";
const std::string kBucket = kDir + "/excavator-20t-bucket.stl";

// The paper's sphere count at 10 cm accuracy (method §2, §6).
constexpr std::size_t kPaperSpheres = 957;

double Deg(core::BinaryAngle a) { return a.raw * (360.0 / 4294967296.0); }

// Generation is the expensive part (a few seconds): one test checks all of
// its results, so the CTest run generates the reference machine once.
TEST(ReferenceMachineTest, GeneratesWithinThePaperBudgetCoveredAndBounded) {
  const GeneratedMachine m = GenerateMachine(kReference);
  EXPECT_EQ(m.name, "excavator-20t");
  EXPECT_DOUBLE_EQ(m.target_accuracy_m, 0.10);
  EXPECT_LE(m.TotalSpheres(), kPaperSpheres);
  for (const LinkReport& r : m.reports) {
    std::printf("%-7s %4zu spheres  beta <= %.4f m (sampled %.4f m)  %zu cells certified, %zu samples\n",
                r.name.c_str(), r.sphere_count, r.beta_m, r.beta_sampled_m, r.certificate_cells, r.samples);
  }
  std::printf("total   %4zu spheres (paper: %zu)\n", m.TotalSpheres(), kPaperSpheres);

  // Every link covered (certificate and dense samples), β within target.
  ASSERT_EQ(m.reports.size(), core::kExcavatorLinkCount);
  for (const LinkReport& r : m.reports) {
    SCOPED_TRACE(r.name);
    EXPECT_GT(r.sphere_count, 0u);
    EXPECT_EQ(r.uncovered_cells, 0u);
    EXPECT_GT(r.certificate_cells, 1000u);
    EXPECT_EQ(r.coverage_gap_m, 0.0);
    EXPECT_GT(r.samples, 10000u);
    EXPECT_LE(r.beta_m, m.target_accuracy_m + 1e-9);
    EXPECT_LE(r.beta_sampled_m, r.beta_m + 1e-9);
  }
  EXPECT_LE(m.beta_max_m, 0.10 + 1e-9);
  // The bucket's teeth row (its accuracy region) at 1 cm, the other links without regions.
  const LinkReport& bucket = m.reports[core::kLinkBucket];
  ASSERT_EQ(bucket.regions.size(), 1u);
  EXPECT_EQ(bucket.regions[0].name, "teeth");
  EXPECT_DOUBLE_EQ(bucket.regions[0].target_m, 0.01);
  EXPECT_EQ(bucket.regions[0].violations, 0u);
  EXPECT_GT(bucket.regions[0].spheres_meeting, 20u);
  EXPECT_LE(bucket.regions[0].beta_bound_m, 0.01 + 1e-9);
  for (std::uint32_t l = 0; l < core::kLinkBucket; ++l) EXPECT_TRUE(m.reports[l].regions.empty());

  // Links, names and modes (method §4: slippery bucket, sticky the rest).
  ASSERT_EQ(m.links.size(), core::kExcavatorLinkCount);
  for (std::uint32_t l = 0; l < core::kExcavatorLinkCount; ++l) {
    EXPECT_EQ(m.links[l].name, kLinkNames[l]);
    EXPECT_EQ(m.links[l].mode, l == core::kLinkBucket ? core::LinkMode::kSlippery : core::LinkMode::kSticky);
    EXPECT_EQ(m.links[l].spheres.size(), m.reports[l].sphere_count);
  }
  EXPECT_EQ(m.machine_id, Fnv1a32(JsonReader::ParseFile(kReference).dump()));
  EXPECT_DOUBLE_EQ(m.suggested_k_m, 0.10);
  EXPECT_EQ(m.kinematics.boom_length_um, 5700000);

  // The model goes into a table image that the core accepts.
  ImageContents c;
  c.machine_id = m.machine_id;
  c.machine_name = m.name;
  c.geometry.nx = 2;
  c.geometry.ny = 2;
  c.geometry.nz = 2;
  c.geometry.voxel_um = 150000;
  c.geometry.code_step_um = 16000;
  c.geometry.origin_um = {0, 0, 0};
  c.codes.assign(8, 10);
  c.links = m.links;
  c.kinematics = m.kinematics;
  c.suggested_k_um = static_cast<std::int32_t>(m.suggested_k_m * 1e6);
  c.sphere_beta_um = static_cast<std::int32_t>(std::ceil(m.beta_max_m * 1e6));
  const std::vector<std::uint8_t> img = BuildTablesImage(c);
  std::vector<std::uint32_t> aligned((img.size() + 3) / 4);
  std::memcpy(aligned.data(), img.data(), img.size());
  core::TablesView view{};
  core::ImageFault fault{};
  ASSERT_EQ(core::ParseTablesImage(reinterpret_cast<const std::uint8_t*>(aligned.data()), img.size(), m.machine_id,
                                   view, fault),
            core::Status::kOk);
  EXPECT_EQ(view.model.TotalSpheres(), m.TotalSpheres());
  EXPECT_EQ(view.model.links[core::kLinkBucket].mode, core::LinkMode::kSlippery);
  EXPECT_EQ(view.kinematics.boom_length_um, 5700000);
}

TEST(ReferenceKinematicsTest, AreThoseOfTheFile) {
  const MachineDescription d = LoadMachineDescription(kReference);
  const core::ExcavatorParams& k = d.kinematics;
  EXPECT_EQ(k.swing_height_um, 1200000);
  EXPECT_EQ(k.boom_foot_x_um, 500000);
  EXPECT_EQ(k.boom_foot_z_um, 900000);
  EXPECT_EQ(k.boom_length_um, 5700000);
  EXPECT_EQ(k.stick_length_um, 2900000);
  EXPECT_EQ(k.bucket_length_um, 1500000);
  EXPECT_EQ(k.base_position_um, (core::Vec3Um{0, 0, 0}));
  EXPECT_EQ(k.base_heading.raw, 0);
  EXPECT_EQ(k.joint_min[core::kSwing].raw, std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(k.joint_max[core::kSwing].raw, std::numeric_limits<std::int32_t>::max());
  EXPECT_NEAR(Deg(k.joint_min[core::kBoom]), -50, 1e-6);
  EXPECT_NEAR(Deg(k.joint_max[core::kBoom]), 60, 1e-6);
  EXPECT_NEAR(Deg(k.joint_min[core::kStick]), -150, 1e-6);
  EXPECT_NEAR(Deg(k.joint_max[core::kStick]), -40, 1e-6);
  EXPECT_NEAR(Deg(k.joint_min[core::kBucket]), -180 + 1e-6, 1e-5);
  EXPECT_NEAR(Deg(k.joint_max[core::kBucket]), 30, 1e-6);
  const double rates[] = {60, 30, 40, 60};
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) EXPECT_NEAR(Deg(k.joint_rate_max_per_s[j]), rates[j], 1e-6);
  EXPECT_DOUBLE_EQ(d.suggested_k_m, 0.10);
  EXPECT_DOUBLE_EQ(d.target_accuracy_m, 0.10);
  // The identity is the canonical dump's hash, as other tools compute it.
  EXPECT_EQ(d.machine_id, Fnv1a32(JsonReader::ParseFile(kReference).dump()));
}

// A 20-tonne class machine (method §6): about 9.9 m reach at ground level
// and 6.7 m dig depth over the joint limits, by a double forward model.
TEST(ReferenceKinematicsTest, ReachAndDigDepthAreThoseOfATwentyTonneMachine) {
  const core::ExcavatorParams k = LoadMachineDescription(kReference).kinematics;
  auto rad = [](core::BinaryAngle a) { return a.raw * (2 * std::numbers::pi / 4294967296.0); };
  const double l1 = k.boom_length_um * 1e-6, l2 = k.stick_length_um * 1e-6, l3 = k.bucket_length_um * 1e-6;
  const double fx = k.boom_foot_x_um * 1e-6, fz = (k.swing_height_um + k.boom_foot_z_um) * 1e-6;
  double reach = 0, depth = 0;
  const int n = 48;
  for (int i = 0; i <= n; ++i) {
    const double t1 = rad(k.joint_min[1]) + (rad(k.joint_max[1]) - rad(k.joint_min[1])) * i / n;
    for (int j = 0; j <= n; ++j) {
      const double t2 = t1 + rad(k.joint_min[2]) + (rad(k.joint_max[2]) - rad(k.joint_min[2])) * j / n;
      for (int b = 0; b <= n; ++b) {
        const double t3 = t2 + rad(k.joint_min[3]) + (rad(k.joint_max[3]) - rad(k.joint_min[3])) * b / n;
        const double x = fx + l1 * std::cos(t1) + l2 * std::cos(t2) + l3 * std::cos(t3);
        const double z = fz + l1 * std::sin(t1) + l2 * std::sin(t2) + l3 * std::sin(t3);
        if (std::fabs(z) < 0.1) reach = std::max(reach, x);
        depth = std::min(depth, z);
      }
    }
  }
  EXPECT_NEAR(reach, 9.9, 0.2);
  EXPECT_NEAR(-depth, 6.7, 0.2);
}

TEST(ReferenceGeometryTest, LinkFramesHoldTheirPins) {
  // The geometry is in each link's frame (core/kinematics/excavator_params.hpp):
  // the boom from its foot pin to its tip pin along x, and so on.
  const MachineDescription d = LoadMachineDescription(kReference);
  const auto& boom = d.links[core::kLinkBoom].geometry;
  const auto& stick = d.links[core::kLinkStick].geometry;
  const auto& bucket = d.links[core::kLinkBucket].geometry;
  EXPECT_TRUE(boom.Inside({0, 0, 0}));
  EXPECT_TRUE(boom.Inside({5.7, 0, 0}));
  EXPECT_TRUE(stick.Inside({0, 0, 0}));
  EXPECT_TRUE(stick.Inside({2.9, 0, 0}));
  EXPECT_TRUE(bucket.Inside({0, 0, 0}));
  EXPECT_TRUE(bucket.Inside({1.499, 0.59, 0}));  // the teeth
  // The tracks stand on the ground; the house is above the swing bearing
  // (bounds of the circumscribed polyhedra, a hair outside the cylinders).
  EXPECT_NEAR(d.links[core::kLinkTracks].geometry.Bounds().min.z, 0.0, kPolyhedronToleranceM);
  EXPECT_GT(d.links[core::kLinkHouse].geometry.Bounds().min.z, -kPolyhedronToleranceM);
  EXPECT_TRUE(d.links[core::kLinkTracks].geometry.Inside({2.2, 1.2, 0.45}));  // front idler
}

// ---- bad descriptions ----

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The reference with `from` replaced by `to` (which must occur once).
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = ReadFile(kReference);
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// The error message of parsing `text` as if it were a file in the
// reference folder (so the bucket STL resolves).
std::string ErrorOf(const std::string& text) {
  try {
    ParseMachineDescription(text, kDir + "/edited.json");
  } catch (const ToolError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

TEST(BadMachineTest, TheReferenceItselfParses) { EXPECT_EQ(ErrorOf(ReadFile(kReference)), ""); }

TEST(BadMachineTest, UnknownTopLevelKey) {
  const std::string msg = ErrorOf(Edited("\"format_version\": 1,", "\"format_version\": 1, \"colour\": \"yellow\","));
  EXPECT_CONTAINS(msg, "edited.json: colour: unknown key");
}

TEST(BadMachineTest, UnknownGeometryKeyNamesThePath) {
  const std::string msg =
      ErrorOf(Edited("\"size_m\": [3.5, 0.42, 0.5]", "\"size_m\": [3.5, 0.42, 0.5], \"mass_kg\": 900"));
  EXPECT_CONTAINS(msg, "links.stick.geometry[0].mass_kg: unknown key");
}

TEST(BadMachineTest, WrongTypeNamesKeyAndFoundValue) {
  const std::string msg = ErrorOf(Edited("\"boom_length_m\": 5.7", "\"boom_length_m\": \"5.7\""));
  EXPECT_CONTAINS(msg, "kinematics.boom_length_m");
  EXPECT_CONTAINS(msg, "expected a number");
  EXPECT_CONTAINS(msg, "found string \"5.7\"");
}

TEST(BadMachineTest, OutOfRangeJointLimit) {
  const std::string msg = ErrorOf(Edited("\"boom\": [-50, 60]", "\"boom\": [-200, 60]"));
  EXPECT_CONTAINS(msg, "kinematics.joint_limits_deg.boom[0]");
  EXPECT_CONTAINS(msg, "out of range");
  EXPECT_CONTAINS(msg, "found -200");
}

TEST(BadMachineTest, JointLimitsInTheWrongOrder) {
  const std::string msg = ErrorOf(Edited("\"stick\": [-150, -40]", "\"stick\": [-40, -150]"));
  EXPECT_CONTAINS(msg, "kinematics.joint_limits_deg.stick");
  EXPECT_CONTAINS(msg, "minimum (-40) must be below the maximum (-150)");
}

TEST(BadMachineTest, RateOutOfRange) {
  const std::string msg = ErrorOf(Edited("\"swing\": 60", "\"swing\": 0"));
  EXPECT_CONTAINS(msg, "kinematics.joint_rate_max_deg_per_s.swing");
  EXPECT_CONTAINS(msg, "out of range");
}

TEST(BadMachineTest, MissingStlNamesDescriptionKeyAndMesh) {
  const std::string msg = ErrorOf(Edited("excavator-20t-bucket.stl", "no-such-bucket.stl"));
  EXPECT_CONTAINS(msg, "edited.json: links.bucket.geometry[0].file");
  EXPECT_CONTAINS(msg, "no-such-bucket.stl");
  EXPECT_CONTAINS(msg, "cannot open");
}

TEST(BadMachineTest, OpenStlIsRefusedWhereASolidIsRequired) {
  // The reference bucket minus its last facet.
  std::string stl = ReadFile(kBucket);
  const auto last = stl.rfind("  facet normal");
  stl.erase(last, stl.find("endfacet", last) + 9 - last);
  const std::string path = (std::filesystem::temp_directory_path() / "stickslip_open_bucket.stl").string();
  std::ofstream(path) << stl;
  const std::string msg = ErrorOf(Edited("\"file\": \"excavator-20t-bucket.stl\"", "\"file\": \"" + path + "\""));
  EXPECT_CONTAINS(msg, "links.bucket.geometry[0].file");
  EXPECT_CONTAINS(msg, "not closed");
}

TEST(BadMachineTest, TruncatedStlNamesTheLine) {
  std::string stl = ReadFile(kBucket);
  stl.resize(stl.size() / 3);
  const std::string path = (std::filesystem::temp_directory_path() / "stickslip_cut_bucket.stl").string();
  std::ofstream(path) << stl;
  const std::string msg = ErrorOf(Edited("\"file\": \"excavator-20t-bucket.stl\"", "\"file\": \"" + path + "\""));
  EXPECT_CONTAINS(msg, "links.bucket.geometry[0].file");
  EXPECT_CONTAINS(msg, "truncated ASCII STL");
  EXPECT_CONTAINS(msg, "line ");
}

TEST(BadMachineTest, MeshInTheWrongUnitsIsCaught) {
  const std::string msg = ErrorOf(
      Edited("\"file\": \"excavator-20t-bucket.stl\"", "\"file\": \"excavator-20t-bucket.stl\", \"scale\": 1000"));
  EXPECT_CONTAINS(msg, "links.bucket.geometry[0].file");
  EXPECT_CONTAINS(msg, "scale");
}

TEST(BadMachineTest, UnknownModeAndType) {
  EXPECT_CONTAINS(ErrorOf(Edited("\"mode\": \"slippery\"", "\"mode\": \"slidy\"")),
                  "links.bucket.mode: expected one of");
  EXPECT_CONTAINS(ErrorOf(Edited("{\"type\": \"box\", \"centre_m\": [1.2", "{\"type\": \"cube\", \"centre_m\": [1.2")),
                  "links.stick.geometry[0].type: expected one of \"box\"");
}

TEST(BadMachineTest, MissingLinkAndMissingKey) {
  EXPECT_CONTAINS(ErrorOf(Edited("\"stick\": {", "\"stik\": {")), "links.stik: unknown key");
  EXPECT_CONTAINS(ErrorOf(Edited("\"bucket_length_m\": 1.5,", "")), "kinematics.bucket_length_m: missing required key");
}

TEST(BadMachineTest, DegenerateCylinderAndNegativeSize) {
  EXPECT_CONTAINS(ErrorOf(Edited("\"to_m\": [0, 0, 1.2]", "\"to_m\": [0, 0, 0.45]")),
                  "links.tracks.geometry[6].to_m: must be at least 1 mm from from_m");
  EXPECT_CONTAINS(ErrorOf(Edited("\"size_m\": [3.5, 0.42, 0.5]", "\"size_m\": [3.5, -0.42, 0.5]")),
                  "links.stick.geometry[0].size_m[1]: out of range");
}

TEST(BadMachineTest, SuggestedKTheControllerWouldRefuse) {
  // The boot check takes 0 (none) or 1 mm .. 5 m: the tool says so first.
  const std::string msg = ErrorOf(Edited("\"suggested_k_m\": 0.10", "\"suggested_k_m\": 0.0005"));
  EXPECT_CONTAINS(msg, "suggested_k_m: expected 0 (none) or 0.001 m to 5 m");
  EXPECT_EQ(ErrorOf(Edited("\"suggested_k_m\": 0.10", "\"suggested_k_m\": 0")), "");
}

TEST(BadMachineTest, NameTooLongForTheImage) {
  const std::string msg =
      ErrorOf(Edited("\"name\": \"excavator-20t\"", "\"name\": \"an-excavator-with-a-very-long-name\""));
  EXPECT_CONTAINS(msg, "name: expected 1 to 24 bytes");
}

TEST(BadMachineTest, SyntaxErrorNamesLineAndColumn) {
  const std::string msg = ErrorOf(Edited("\"suggested_k_m\": 0.10,", "\"suggested_k_m\": 0.10,,"));
  EXPECT_CONTAINS(msg, "edited.json: line 6, column");
  EXPECT_CONTAINS(msg, "invalid JSON");
}

TEST(BadMachineTest, AccuracyOverrideOutOfRange) {
  try {
    GenerateMachine(kReference, 5.0);
    FAIL() << "expected a ToolError";
  } catch (const ToolError& e) {
    EXPECT_CONTAINS(e.what(), "accuracy: out of range");
  }
}

TEST(MachineIdTest, ChangesWithContentNotWithLayout) {
  const std::string text = ReadFile(kReference);
  const auto id = ParseMachineDescription(text, kDir + "/a.json").machine_id;
  std::string spaced = text;
  spaced.insert(spaced.find("\"name\""), "\n\n   ");
  EXPECT_EQ(ParseMachineDescription(spaced, kDir + "/b.json").machine_id, id);
  EXPECT_NE(
      ParseMachineDescription(Edited("\"boom_length_m\": 5.7", "\"boom_length_m\": 5.71"), kDir + "/c.json").machine_id,
      id);
}

TEST(MachineAngleTest, DegreesToBinaryAngles) {
  EXPECT_EQ(AngleFromDegrees(180).raw, std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(AngleFromDegrees(-180).raw, std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(AngleFromDegrees(90).raw, core::kAngle90.raw);
  EXPECT_EQ(AngleFromDegrees(-90).raw, core::kAngleMinus90.raw);
  EXPECT_EQ(AngleFromDegrees(60).raw, core::AngleFromMillidegrees(60000).raw);
}

// Every link is checked by the controller: one without spheres would run
// with no collision avoidance at all, so it is refused.
TEST(MachineEmptyLinkTest, ALinkWithoutGeometryIsRefused) {
  const std::string text = Edited(
      "\"stick\": {\n      \"mode\": \"sticky\",\n      \"geometry\": [\n        {\"type\": \"box\", \"centre_m\": "
      "[1.2, 0, 0.05], \"size_m\": [3.5, 0.42, 0.5]}\n      ]",
      "\"stick\": {\n      \"mode\": \"sticky\",\n      \"geometry\": [\n      ]");
  const std::string msg = ErrorOf(text);
  EXPECT_CONTAINS(msg, "edited.json: links.stick.geometry: is empty");
  EXPECT_CONTAINS(msg, "needs at least one part");
}

TEST(MachineEmptyLinkTest, GenerationRefusesALinkWithoutSpheres) {
  // A description whose parser was bypassed: the generator still refuses.
  MachineDescription d = LoadMachineDescription(kReference);
  d.links[core::kLinkTracks].geometry = LinkGeometry{};
  try {
    (void)GenerateMachine(d, 0.5);
    FAIL() << "expected a ToolError";
  } catch (const ToolError& e) {
    EXPECT_CONTAINS(e.what(), "excavator-20t.json: links.tracks.geometry: yields no spheres");
  }
}

// ---- hostile JSON (the machine id hashes the parsed document) ----

TEST(HostileMachineJsonTest, DeepNestingIsRefusedBeforeTheIdentityHash) {
  // 100 000 levels overflowed the stack of json.dump() in the id hash, which
  // runs before "name" is checked.
  const std::string msg = ErrorOf(
      Edited("\"name\": \"excavator-20t\"", "\"name\": " + std::string(100000, '[') + std::string(100000, ']')));
  EXPECT_CONTAINS(msg, "edited.json: line ");
  EXPECT_CONTAINS(msg, "nested more than 64 deep");
}

TEST(HostileMachineJsonTest, HugeNumberIsLocated) {
  const std::string msg = ErrorOf(Edited("\"boom_length_m\": 5.7", "\"boom_length_m\": 1e400"));
  EXPECT_CONTAINS(msg, "edited.json: line ");
  EXPECT_CONTAINS(msg, "number out of range: 1e400");
}

TEST(HostileMachineJsonTest, DuplicateKeyIsRefused) {
  const std::string msg = ErrorOf(Edited("\"boom_length_m\": 5.7", "\"boom_length_m\": 5.7, \"boom_length_m\": 57"));
  EXPECT_CONTAINS(msg, "edited.json: line ");
  EXPECT_CONTAINS(msg, "duplicate key \"boom_length_m\" in kinematics");
}

}  // namespace
}  // namespace tools::machine

namespace tools::machine {
namespace {

const std::string kTeeth =
    R"({"name": "teeth", "centre_m": [1.5, 0, 0], "size_m": [0.02, 1.22, 0.02], "target_accuracy_m": 0.01})";

TEST(BadMachineTest, AccuracyRegionIsReadWithItsKeysChecked) {
  const MachineDescription d = ParseMachineDescription(ReadFile(kReference), kDir + "/edited.json");
  ASSERT_EQ(d.links[core::kLinkBucket].regions.size(), 1u);
  EXPECT_EQ(d.links[core::kLinkBucket].regions[0].name, "teeth");
  EXPECT_DOUBLE_EQ(d.links[core::kLinkBucket].regions[0].accuracy_m, 0.01);
  EXPECT_CONTAINS(ErrorOf(Edited("\"target_accuracy_m\": 0.01}", "\"target_accuracy_m\": 0.001}")),
                  "links.bucket.accuracy_regions[0].target_accuracy_m");
  EXPECT_CONTAINS(ErrorOf(Edited("\"target_accuracy_m\": 0.01}", "\"target_accuracy_m\": 0.01, \"colour\": 1}")),
                  "links.bucket.accuracy_regions[0].colour: unknown key");
  EXPECT_CONTAINS(ErrorOf(Edited(kTeeth, kTeeth + ", " + kTeeth)), "\"teeth\" names two regions of this link");
  EXPECT_CONTAINS(ErrorOf(Edited("\"size_m\": [0.02, 1.22, 0.02]", "\"size_m\": [0.02, 0, 0.02]")),
                  "links.bucket.accuracy_regions[0].size_m[1]");
  EXPECT_CONTAINS(
      ErrorOf(Edited(kTeeth, R"({"centre_m": [1.5, 0, 0], "size_m": [1, 1, 1], "target_accuracy_m": 0.01})")),
      "links.bucket.accuracy_regions[0].name");
}

}  // namespace
}  // namespace tools::machine
