// Host-side generator of the firmware tests' inputs: table images (through
// tools::BuildTablesImage, the writer the table tools use) and run scripts
// (the binary layout of hal/common/run_script.hpp), plus the corrupted
// images for the boot-validation tests.
//
//   stickslip-fw-testdata OUTDIR [--paper]
//
// writes OUTDIR/
//   demo.img, demo.run           small site (168k voxels, 46 spheres): a
//                                floor the bucket slides on, an operator
//                                fault and its acknowledgement
//   bad_magic.img, bad_version.img, oversize.img, bad_crc.img
//                                demo.img with exactly one check broken
//   other_machine.run            demo.run, but for another machine id
//   demo.machine_id              demo.img's machine id, hex text
//   demo_pipe.img                demo.img with a pipe across the bucket's path
// and with --paper the paper's configuration (method §6): 133x133x93 =
// 1,645,077 voxels at 15 cm and 957 spheres, for the cost report:
//   paper.img, paper_nominal.run (free motion), paper_climb.run and
//   paper_climb_all_on.run (the push where it climbs), paper_worst.run (every
//   bucket sphere in slippery contact, each cycle re-checked), and
//   paper_overrun.run (a 0.1 ms period the cycle cannot keep),
//   paper_pipe.img (paper.img with a pipe on the floor across the slide).
//
// The machine is the shared synthetic excavator's chain (boom 5.7 m, stick
// 2.9 m, bucket 1.5 m) with its own mounting and joint ranges. Its bucket
// is modelled by a flat grid of spheres under the bucket frame, so that
// with the bucket level a floor touches every bucket sphere at once: the
// filter's worst case.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "core/kinematics/excavator_kinematics.hpp"
#include "core/tables/image_format.hpp"
#include "hal/common/run_script.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/synthetic_excavator.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/tables/image_writer.hpp"

namespace {

using core::AngleFromMillidegrees;
using core::kUmPerM;

constexpr std::int32_t Mm(double mm) { return static_cast<std::int32_t>(mm * 1000.0); }

// boom + stick + bucket = 0: the bucket frame is level, its grid horizontal.
core::JointAngles LevelBucketJoints() {
  core::JointAngles q{};
  q.q[core::kSwing] = AngleFromMillidegrees(0);
  q.q[core::kBoom] = AngleFromMillidegrees(10000);
  q.q[core::kStick] = AngleFromMillidegrees(-80000);
  q.q[core::kBucket] = AngleFromMillidegrees(70000);
  return q;
}

// Spheres along a segment of a link's x axis, `rows` copies spread across y.
void Row(std::vector<core::SphereUm>& out, int count, std::int32_t x0, std::int32_t x1, std::int32_t z,
         std::int32_t radius, int rows = 1, std::int32_t y_span = 0) {
  for (int r = 0; r < rows; ++r) {
    const std::int32_t y =
        rows == 1 ? 0 : -y_span / 2 + static_cast<std::int32_t>(std::int64_t{y_span} * r / (rows - 1));
    for (int i = 0; i < count; ++i) {
      const std::int32_t x = count == 1 ? x0 : x0 + static_cast<std::int32_t>(std::int64_t{x1 - x0} * i / (count - 1));
      out.push_back({{x, y, z}, radius});
    }
  }
}

constexpr std::int32_t kBucketGridZUm = -300000;  // the grid's plane in the bucket frame
constexpr std::int32_t kBucketSphereRadiusUm = 120000;

std::vector<tools::ImageLink> MachineLinks(bool paper) {
  std::vector<tools::ImageLink> links(core::kExcavatorLinkCount);
  links[core::kLinkTracks].name = "tracks";
  links[core::kLinkHouse].name = "house";
  links[core::kLinkBoom].name = "boom";
  links[core::kLinkStick].name = "stick";
  links[core::kLinkBucket].name = "bucket";
  links[core::kLinkBucket].mode = core::LinkMode::kSlippery;
  if (paper) {
    // 200 + 250 + 200 + 150 + 157 = 957 spheres, as in the paper.
    Row(links[core::kLinkTracks].spheres, 25, Mm(-2000), Mm(2000), Mm(500), Mm(450), 8, Mm(2800));
    Row(links[core::kLinkHouse].spheres, 25, Mm(-1500), Mm(1500), Mm(-400), Mm(400), 10, Mm(2200));
    Row(links[core::kLinkBoom].spheres, 50, Mm(0), Mm(5700), 0, Mm(350), 4, Mm(600));
    Row(links[core::kLinkStick].spheres, 50, Mm(0), Mm(2900), 0, Mm(250), 3, Mm(400));
    Row(links[core::kLinkBucket].spheres, 13, Mm(200), Mm(1500), kBucketGridZUm, kBucketSphereRadiusUm, 12, Mm(1100));
    links[core::kLinkBucket].spheres.push_back({{Mm(850), 0, kBucketGridZUm}, kBucketSphereRadiusUm});
  } else {
    Row(links[core::kLinkTracks].spheres, 3, Mm(-2000), Mm(2000), Mm(500), Mm(500), 2, Mm(2800));
    Row(links[core::kLinkHouse].spheres, 3, Mm(-1500), Mm(1500), Mm(-400), Mm(500), 2, Mm(2000));
    Row(links[core::kLinkBoom].spheres, 8, Mm(0), Mm(5700), 0, Mm(400));
    // The stick's row ends 0.5 m short of the bucket pin, so that the
    // bucket, not the sticky stick, reaches the floor first.
    Row(links[core::kLinkStick].spheres, 6, Mm(0), Mm(2400), 0, Mm(300));
    Row(links[core::kLinkBucket].spheres, 5, Mm(200), Mm(1500), kBucketGridZUm, kBucketSphereRadiusUm, 4, Mm(1000));
  }
  return links;
}

// Lowest world height of the bucket grid's sphere centres at joints q.
std::int32_t BucketGridHeightUm(const core::ExcavatorParams& p, const core::JointAngles& q) {
  const core::ExcavatorPoses poses = core::ForwardKinematics(p, q);
  return core::Apply(poses.link[core::kLinkBucket], {Mm(850), 0, kBucketGridZUm}).z;
}

// Where the bucket grid's centre is at joints q, in world µm.
core::Vec3Um BucketGridCentreUm(const core::ExcavatorParams& p, const core::JointAngles& q) {
  const core::ExcavatorPoses poses = core::ForwardKinematics(p, q);
  return core::Apply(poses.link[core::kLinkBucket], {Mm(850), 0, kBucketGridZUm});
}

// Fine bricks over a window of the floor (core/map/brick_grid.hpp): every
// voxel of the window whose centre lies less than 45 cm above the floor
// plane and whose voxel reaches above it, split n^3, each fine code the
// exact distance of its centre to the plane rounded down.
struct BrickWindow {
  core::Vec3Um centre_um;  // the window's centre (x, y)
  std::uint32_t half_i = 0, half_j = 0;
  std::uint32_t subdivision = 0;  // 0: no bricks
  std::int32_t fine_step_um = 2000;
};

struct Site {
  core::VoxelGridGeometry geometry;
  std::int32_t floor_z_um;  // obstacle: everything below this plane
  BrickWindow bricks{};
};

std::uint32_t WindowStart(std::int32_t centre_um, std::int32_t origin_um, std::int32_t rho, std::uint32_t half,
                          std::uint32_t n) {
  const std::int64_t c = (std::int64_t{centre_um} - origin_um) / rho;
  return static_cast<std::uint32_t>(std::clamp<std::int64_t>(c - half, 0, n));
}

tools::BrickData FloorBricks(const Site& s, const std::vector<std::uint8_t>& codes) {
  tools::BrickData b;
  const BrickWindow& w = s.bricks;
  if (w.subdivision == 0) return b;
  const auto& g = s.geometry;
  const std::uint32_t n = w.subdivision;
  const std::int32_t rf = g.voxel_um / static_cast<std::int32_t>(n);
  b.subdivision = n;
  b.fine_code_step_um = w.fine_step_um;
  const std::uint32_t e = core::kBrickSuperblockEdge;
  const std::uint32_t sx = (g.nx + e - 1) / e, sy = (g.ny + e - 1) / e, sz = (g.nz + e - 1) / e;
  b.directory.assign(std::size_t{sx} * sy * sz, core::kNoBrick);
  const std::uint32_t i0 = WindowStart(w.centre_um.x, g.origin_um.x, g.voxel_um, w.half_i, g.nx);
  const std::uint32_t j0 = WindowStart(w.centre_um.y, g.origin_um.y, g.voxel_um, w.half_j, g.ny);
  std::uint16_t count = 0;
  for (std::uint32_t k = 0; k < g.nz; ++k) {
    const std::int64_t base_z = std::int64_t{g.origin_um.z} + std::int64_t{k} * g.voxel_um;
    const std::int64_t centre_d = base_z + g.voxel_um / 2 - s.floor_z_um;
    if (base_z + g.voxel_um <= s.floor_z_um || centre_d >= 450000) continue;
    for (std::uint32_t j = j0; j < std::min<std::uint32_t>(g.ny, j0 + 2 * w.half_j); ++j) {
      for (std::uint32_t i = i0; i < std::min<std::uint32_t>(g.nx, i0 + 2 * w.half_i); ++i) {
        std::uint16_t& t = b.directory[(std::size_t{k / e} * sy + j / e) * sx + i / e];
        if (t == core::kNoBrick) {
          t = static_cast<std::uint16_t>(b.tables.size() / core::kBrickTableEntries);
          b.tables.resize(b.tables.size() + core::kBrickTableEntries, core::kNoBrick);
        }
        b.tables[std::size_t{t} * core::kBrickTableEntries + ((k % e) * e + j % e) * e + i % e] = count++;
        b.band_max_code = std::max(b.band_max_code, codes[(std::size_t{k} * g.ny + j) * g.nx + i]);
        for (std::uint32_t f = 0; f < n * n * n; ++f) {
          const std::int64_t d = base_z + std::int64_t{f / (n * n)} * rf + rf / 2 - s.floor_z_um;
          const std::int64_t code = d <= 0 ? 0 : std::min<std::int64_t>(core::kCodeMax, d / w.fine_step_um);
          b.codes.push_back(static_cast<std::uint8_t>(code));
        }
      }
    }
  }
  b.fine_slack_um = w.fine_step_um;
  return b;
}

// Codes: the exact distance from each voxel centre to the floor plane,
// rounded down to the code step (method §2: conservative), 0 below it.
std::vector<std::uint8_t> FloorCodes(const Site& s) {
  const auto& g = s.geometry;
  std::vector<std::uint8_t> codes(std::size_t{g.nx} * g.ny * g.nz);
  for (std::uint32_t k = 0; k < g.nz; ++k) {
    const std::int64_t centre_z = std::int64_t{g.origin_um.z} + std::int64_t{k} * g.voxel_um + g.voxel_um / 2;
    const std::int64_t d = centre_z - s.floor_z_um;
    const std::int64_t code = d <= 0 ? 0 : std::min<std::int64_t>(core::kCodeMax, d / g.code_step_um);
    const std::size_t layer = std::size_t{k} * g.nx * g.ny;
    for (std::size_t i = 0; i < std::size_t{g.nx} * g.ny; ++i) codes[layer + i] = static_cast<std::uint8_t>(code);
  }
  return codes;
}

std::vector<std::uint8_t> BuildImage(bool paper, std::uint32_t machine_id, const Site& site,
                                     const std::vector<core::CapsuleUm>& utilities = {}) {
  tools::ImageContents c;
  c.machine_id = machine_id;
  c.machine_name = paper ? "fw-test-paper" : "fw-test-demo";
  c.site_id = tools::Fnv1a32(paper ? "fw-test-paper-site" : "fw-test-demo-site");
  c.geometry = site.geometry;
  c.codes = FloorCodes(site);
  c.bricks = FloorBricks(site, c.codes);
  c.links = MachineLinks(paper);
  c.kinematics = tools::BoardTestExcavatorParams();
  c.suggested_k_um = 100000;
  c.map_slack_um = (site.geometry.voxel_um * 866 + 999) / 1000 + site.geometry.code_step_um;
  c.sphere_beta_um = 0;
  c.utilities = utilities;
  return tools::BuildTablesImage(c);
}

struct Phase {
  std::uint32_t cycles;
  std::int16_t reach, swing, lift, curl;
  std::uint8_t flags;  // bit 0 acknowledge, bit 1 operator link lost
};

std::vector<std::uint8_t> BuildScript(const std::vector<Phase>& phases, std::uint32_t machine_id,
                                      const core::JointAngles& initial, std::int32_t noise,
                                      std::uint32_t period_us = 10000) {
  std::uint32_t cycles = 0;
  for (const Phase& ph : phases) cycles += ph.cycles;
  std::vector<std::uint8_t> s(hal::kRunScriptHeaderBytes + std::size_t{cycles} * hal::kRunScriptCommandBytes, 0);
  using core::image::WriteI32;
  using core::image::WriteU16;
  using core::image::WriteU32;
  WriteU32(&s[0], hal::kRunScriptMagic);
  WriteU16(&s[4], hal::kRunScriptVersion);
  WriteU32(&s[8], cycles);
  WriteU32(&s[12], period_us);
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) WriteI32(&s[16 + 4 * j], initial.q[j].raw);
  WriteU32(&s[32], 50000);    // 50 ms hydraulic lag
  WriteI32(&s[36], 1 << 12);  // encoder: 2^20 steps per turn
  WriteI32(&s[40], noise);
  WriteU32(&s[44], 12345);
  WriteI32(&s[48], 100000);  // k = 10 cm
  WriteU32(&s[52], machine_id);
  WriteU32(&s[64], 0x53544E31u);  // the operator station "STN1"; the link's default timeout and delay
  std::size_t at = hal::kRunScriptHeaderBytes;
  for (const Phase& ph : phases) {
    for (std::uint32_t i = 0; i < ph.cycles; ++i, at += hal::kRunScriptCommandBytes) {
      WriteU16(&s[at + 0], static_cast<std::uint16_t>(ph.reach));
      WriteU16(&s[at + 2], static_cast<std::uint16_t>(ph.swing));
      WriteU16(&s[at + 4], static_cast<std::uint16_t>(ph.lift));
      WriteU16(&s[at + 6], static_cast<std::uint16_t>(ph.curl));
      s[at + 8] = ph.flags;
    }
  }
  return s;
}

void Write(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  tools::WriteFileAtomically(path.string(), std::string(bytes.begin(), bytes.end()));
}

// A copy of `image` with one header field changed and the CRC made valid
// again, so that exactly the intended check fails.
std::vector<std::uint8_t> WithField(std::vector<std::uint8_t> image, std::size_t offset, std::uint32_t value,
                                    bool width16) {
  if (width16) {
    core::image::WriteU16(&image[offset], static_cast<std::uint16_t>(value));
  } else {
    core::image::WriteU32(&image[offset], value);
  }
  core::image::WriteU32(&image[core::image::offset::kCrc], core::image::ComputeImageCrc(image.data(), image.size()));
  return image;
}

void WriteDemo(const std::filesystem::path& dir) {
  const std::uint32_t id = tools::Fnv1a32("stickslip firmware test machine");
  const core::ExcavatorParams params = tools::BoardTestExcavatorParams();
  const core::JointAngles q0 = LevelBucketJoints();
  // ρ = 20 cm, δ = 2 cm; the floor 0.6 m below the bucket grid at start.
  Site site{{70, 60, 40, {-3 * kUmPerM, -6 * kUmPerM, -3 * kUmPerM}, 200000, 20000}, 0};
  site.floor_z_um = BucketGridHeightUm(params, q0) - 600000;
  // 5 cm bricks over 3.2 x 3.2 m of the floor under the bucket's start (the
  // image stays small enough for the ROM test to see two passes in a run).
  site.bricks = {BucketGridCentreUm(params, q0), 8, 8, 4, 2000};
  const std::vector<std::uint8_t> image = BuildImage(false, id, site);
  Write(dir / "demo.img", image);
  // The same tables with a pipe (a utility, sticky for every link) across
  // the bucket's path at its height, 1.8 m ahead of its start.
  const core::Vec3Um ahead = BucketGridCentreUm(params, q0);
  const core::CapsuleUm pipe{
      {ahead.x + 1800000, ahead.y - 3000000, ahead.z}, {ahead.x + 1800000, ahead.y + 3000000, ahead.z}, 150000};
  Write(dir / "demo_pipe.img", BuildImage(false, id, site, {pipe}));
  char id_text[16];
  std::snprintf(id_text, sizeof id_text, "0x%08x\n", id);
  tools::WriteFileAtomically((dir / "demo.machine_id").string(), id_text);

  const std::vector<Phase> phases = {
      {20, 0, 0, 0, 0, 0},         // at rest
      {110, 0, 0, -800, 0, 0},     // down onto the floor: slippery stop on z
      {90, 600, 300, -600, 0, 0},  // out, swing and down: slides along the floor
      {60, -800, 0, -300, 0, 0},   // in and down: slides back
      {30, 0, 0, 1000, 0, 0},      // up, free
      {25, 0, 0, 0, 0, 2},         // operator link lost for 250 ms: the 200 ms timeout, safe state
      {5, 300, 0, 0, 0, 1},        // acknowledge off neutral: still held
      {5, 0, 0, 0, 0, 1},          // acknowledge at neutral: released
      {20, 500, -400, 0, 200, 0},  // free motion with curl
  };
  Write(dir / "demo.run", BuildScript(phases, id, q0, 2048));
  Write(dir / "other_machine.run", BuildScript(phases, id ^ 0x00010000u, q0, 2048));

  using namespace core::image;
  std::vector<std::uint8_t> bad_magic = WithField(image, offset::kMagic, 0x504C5354u, false);  // "TSLP"
  Write(dir / "bad_magic.img", bad_magic);
  Write(dir / "bad_version.img", WithField(image, offset::kVersion, kFormatVersion + 1, true));
  // Declares more bytes than the 2 MiB flash slot holds.
  Write(dir / "oversize.img", WithField(image, offset::kImageSize, 3u << 20, false));
  std::vector<std::uint8_t> flipped = image;
  flipped[ReadU32(&image[offset::kCodesOffset]) + 1000] ^= 0x10;  // one bit of one voxel code
  Write(dir / "bad_crc.img", flipped);
  // CRC-valid images whose meaning is wrong: a 2147 m boom (its field is the
  // kinematics' eighth int32), and a boom link that gave its spheres to the
  // house, so that it would never be checked.
  const std::uint32_t kin = ReadU32(&image[offset::kKinematicsOffset]);
  Write(dir / "huge_boom.img", WithField(image, kin + 4 * 7, 0x7FFFFFFFu, false));
  const std::size_t house = ReadU32(&image[offset::kLinksOffset]) + core::kLinkHouse * kLinkRecordBytes;
  const std::size_t boom = house + kLinkRecordBytes;
  std::vector<std::uint8_t> no_boom = WithField(
      image, house + link_offset::kSphereCount,
      ReadU32(&image[house + link_offset::kSphereCount]) + ReadU32(&image[boom + link_offset::kSphereCount]), false);
  no_boom = WithField(
      no_boom, boom + link_offset::kFirstSphere,
      ReadU32(&image[boom + link_offset::kFirstSphere]) + ReadU32(&image[boom + link_offset::kSphereCount]), false);
  Write(dir / "empty_link.img", WithField(no_boom, boom + link_offset::kSphereCount, 0, false));

  std::cout << "demo: machine id 0x" << std::hex << id << std::dec << ", " << image.size() << " bytes, floor at "
            << site.floor_z_um << " um\n";
}

void WritePaper(const std::filesystem::path& dir) {
  const std::uint32_t id = tools::Fnv1a32("stickslip firmware paper-size machine");
  const core::ExcavatorParams params = tools::BoardTestExcavatorParams();
  const core::JointAngles q0 = LevelBucketJoints();
  // 133 x 133 x 93 voxels of 15 cm: 19.95 x 19.95 x 13.95 m, 1,645,077 voxels.
  Site site{{133, 133, 93, {-9975000, -9975000, -4500000}, 150000, 10000}, 0};
  const std::int32_t grid_z = BucketGridHeightUm(params, q0);
  // Contact threshold of a grid sphere: code * δ < k + ρ√3/2 + r. Start 3 cm
  // above it, so that the first commanded descent puts every bucket sphere
  // in slippery contact.
  site.floor_z_um = grid_z - (100000 + 129904 + kBucketSphereRadiusUm + 30000);
  // 2.5 cm bricks over 3.6 x 2.4 m of the floor under the bucket: the worst
  // case reads them for every bucket sphere.
  site.bricks = {BucketGridCentreUm(params, q0), 12, 8, 6, 2000};
  const std::vector<std::uint8_t> image = BuildImage(true, id, site);
  Write(dir / "paper.img", image);
  // The same with a pipe of 20 cm lying on the floor across the bucket's
  // slide, 1.3 m ahead: the worst case of the utilities' pass, with the
  // bucket's spheres stopped against it (tools/firmware_report.sh).
  const core::Vec3Um under = BucketGridCentreUm(params, q0);
  const core::CapsuleUm pipe{{under.x + 1300000, under.y - 5000000, site.floor_z_um + 200000},
                             {under.x + 1300000, under.y + 5000000, site.floor_z_um + 200000},
                             200000};
  Write(dir / "paper_pipe.img", BuildImage(true, id, site, {pipe}));
  // Nominal: up, out and swinging, away from every obstacle.
  Write(dir / "paper_nominal.run", BuildScript({{5, 0, 0, 0, 0, 0}, {60, 500, 400, 600, 0, 0}}, id, q0, 0));
  // Worst case: down, out and swinging at once (all three components, so
  // each contact sphere reads its 7 neighbours), sliding on the floor.
  Write(dir / "paper_worst.run", BuildScript({{5, 0, 0, 0, 0, 0}, {60, 400, 300, -1000, 0, 0}}, id, q0, 0));
  // The same push from where, held for 370 cycles, it first climbs (all
  // three re-checks of the tangent rule, the case the work budget exists
  // for): the measured joints of that cycle at bca5147. And the same with
  // every optional feature on and a curl in the command: approach band
  // b = 20 cm (bytes 80..83), the stick-tracks, bucket-tracks and
  // bucket-house pairs (84..87), warning band w = 20 cm (88..91) and curl in
  // contact (byte 77), which doubles the re-checks.
  const core::JointAngles before_climb{
      {{0x0294a000}, {0x039dc000}, {static_cast<std::int32_t>(0xd535c000u)}, {0x272c6000}}};
  Write(dir / "paper_climb.run", BuildScript({{5, 0, 0, 0, 0, 0}, {25, 400, 300, -1000, 0, 0}}, id, before_climb, 0));
  std::vector<std::uint8_t> all_on =
      BuildScript({{5, 0, 0, 0, 0, 0}, {25, 400, 300, -1000, -300, 0}}, id, before_climb, 0);
  all_on[77] = 1;
  core::image::WriteI32(&all_on[80], 200000);
  core::image::WriteU32(&all_on[84], 0x20C);
  core::image::WriteU32(&all_on[88], 200000);
  Write(dir / "paper_climb_all_on.run", all_on);
  // A 20 µs period, the board's shortest: a moving cycle at this size needs
  // about four times that (QEMU runs one instruction per ns), so the board
  // overruns and the controller must latch kCycleOverrun.
  Write(dir / "paper_overrun.run", BuildScript({{5, 0, 0, 0, 0, 0}, {20, 500, 400, 600, 0, 0}}, id, q0, 0, 20));
  std::cout << "paper: machine id 0x" << std::hex << id << std::dec << ", " << image.size() << " bytes, "
            << site.geometry.nx * site.geometry.ny * site.geometry.nz << " voxels, floor at " << site.floor_z_um
            << " um, bucket grid at " << grid_z << " um\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2 || argc > 3 || (argc == 3 && std::string(argv[2]) != "--paper")) {
      throw tools::ToolError("command line", "arguments", "usage: stickslip-fw-testdata OUTDIR [--paper]");
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    WriteDemo(dir);
    if (argc == 3) WritePaper(dir);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "stickslip-fw-testdata: " << e.what() << "\n";
    return 2;
  }
}
