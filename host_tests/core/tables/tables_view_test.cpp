// ParseTablesImage (core/tables/tables_view.hpp) on images built with the
// tools' writer (tools/tables/image_writer.hpp), then corrupted field by
// field with the CRC fixed up, so that each deeper check is reached and must
// report its own ImageFault and status.
#include "core/tables/tables_view.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/tables/crc32.hpp"
#include "tools/tables/image_writer.hpp"

namespace {

using core::ImageFault;
using core::Status;
namespace off = core::image::offset;

constexpr std::uint32_t kMachineId = 0x5EED1234u;

core::ExcavatorParams Kinematics() {
  core::ExcavatorParams p{};
  p.base_position_um = {1000000, 2000000, 0};
  p.base_heading = core::AngleFromMillidegrees(30000);
  p.swing_height_um = 1500000;
  p.boom_foot_x_um = 200000;
  p.boom_foot_z_um = 300000;
  p.boom_length_um = 5700000;
  p.stick_length_um = 2900000;
  p.bucket_length_um = 1500000;
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    p.joint_min[j] = core::AngleFromMillidegrees(-60000 - 1000 * static_cast<std::int32_t>(j));
    p.joint_max[j] = core::AngleFromMillidegrees(60000 + 1000 * static_cast<std::int32_t>(j));
    p.joint_rate_max_per_s[j] = core::AngleFromMillidegrees(20000 + 1000 * static_cast<std::int32_t>(j));
  }
  return p;
}

tools::ImageContents Contents(bool with_kinematics = true) {
  tools::ImageContents c;
  c.machine_id = kMachineId;
  c.machine_name = "test-excavator-20t";
  c.site_id = 0xABCDEF01u;
  c.geometry = {4, 3, 2, {-100000, 0, 5}, 100000, 10000};
  for (int n = 0; n < 24; ++n) c.codes.push_back(static_cast<std::uint8_t>(3 * n + 1));
  const char* names[5] = {"tracks", "house", "boom", "stick", "bucket"};
  for (int l = 0; l < 5; ++l) {
    tools::ImageLink link;
    link.name = names[l];
    link.mode = l == 4 ? core::LinkMode::kSlippery : core::LinkMode::kSticky;
    for (int s = 0; s <= l % 3; ++s) link.spheres.push_back({{100 * l, -200 * s, 7}, 1000 + 10 * l + s});
    c.links.push_back(link);
  }
  if (with_kinematics) c.kinematics = Kinematics();
  c.suggested_k_um = 150000;
  c.map_slack_um = 123456;
  c.sphere_beta_um = 45678;
  return c;
}

void FixCrc(std::vector<std::uint8_t>& img) {
  core::image::WriteU32(img.data() + off::kCrc, core::image::ComputeImageCrc(img.data(), img.size()));
}

struct Parsed {
  Status status;
  ImageFault fault;
  core::TablesView view;
};

Parsed Parse(const std::vector<std::uint8_t>& img, std::uint32_t expected = kMachineId) {
  Parsed p{};
  p.status = core::ParseTablesImage(img.data(), img.size(), expected, p.view, p.fault);
  return p;
}

// Expect the specific fault and its documented status.
void ExpectFault(const std::vector<std::uint8_t>& img, ImageFault fault, const char* what) {
  const Parsed p = Parse(img);
  EXPECT_EQ(p.fault, fault) << what << ": got \"" << core::ImageFaultName(p.fault) << "\"";
  EXPECT_EQ(p.status, core::ImageFaultStatus(fault)) << what;
  EXPECT_NE(p.status, Status::kOk) << what;
  // Nothing half-filled is left behind (regression: links and the map read
  // before the fault used to stay in the view).
  EXPECT_FALSE(p.view.has_kinematics) << what;
  EXPECT_EQ(p.view.model.link_count, 0u) << what;
  EXPECT_EQ(p.view.map.codes(), nullptr) << what;
  EXPECT_EQ(p.view.info.image_bytes, 0u) << what;
  core::VoxelIndex v{};
  EXPECT_FALSE(p.view.map.Locate({0, 0, 0}, v)) << what;
}

// Field positions computed from the header of a valid image.
std::uint32_t U32(const std::vector<std::uint8_t>& img, std::size_t at) {
  return core::image::ReadU32(img.data() + at);
}
void SetU32(std::vector<std::uint8_t>& img, std::size_t at, std::uint32_t v) {
  core::image::WriteU32(img.data() + at, v);
}
void SetU16(std::vector<std::uint8_t>& img, std::size_t at, std::uint16_t v) {
  core::image::WriteU16(img.data() + at, v);
}
std::size_t LinkRecord(const std::vector<std::uint8_t>& img, std::uint32_t l) {
  return U32(img, off::kLinksOffset) + l * core::image::kLinkRecordBytes;
}
std::size_t SphereRecord(const std::vector<std::uint8_t>& img, std::uint32_t s) {
  return U32(img, off::kSpheresOffset) + s * core::image::kSphereRecordBytes;
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  constexpr std::uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  static_assert(core::Crc32(kCheck, 9) == 0xCBF43926u);  // zlib / IEEE 802.3
  static_assert(core::Crc32(kCheck, 0) == 0u);
  static_assert(core::Crc32Finish(core::Crc32Update(core::Crc32Update(core::kCrc32Init, kCheck, 4), kCheck + 4, 5)) ==
                0xCBF43926u);
  SUCCEED();
}

TEST(TablesImage, LittleEndianFieldAccess) {
  std::uint8_t b[4] = {};
  core::image::WriteU32(b, 0x01020304u);
  EXPECT_EQ(b[0], 4);
  EXPECT_EQ(b[3], 1);
  EXPECT_EQ(core::image::ReadU32(b), 0x01020304u);
  core::image::WriteI32(b, -2);
  EXPECT_EQ(core::image::ReadI32(b), -2);
  core::image::WriteU16(b, 0xBEEF);
  EXPECT_EQ(core::image::ReadU16(b), 0xBEEF);
  static_assert(core::image::kMagic == ('S' | ('S' << 8) | ('L' << 16) | (std::uint32_t{'P'} << 24)));
}

TEST(TablesImage, AValidImageParsesWithEveryField) {
  const std::vector<std::uint8_t> img = tools::BuildTablesImage(Contents());
  const Parsed p = Parse(img);
  ASSERT_EQ(p.status, Status::kOk) << core::ImageFaultName(p.fault);
  EXPECT_EQ(p.fault, ImageFault::kNone);
  const core::TablesView& v = p.view;
  EXPECT_EQ(v.info.format_version, core::image::kFormatVersion);
  EXPECT_EQ(v.info.image_bytes, img.size());
  EXPECT_EQ(v.info.crc32, U32(img, off::kCrc));
  EXPECT_EQ(v.info.machine_id, kMachineId);
  EXPECT_STREQ(v.info.machine_name, "test-excavator-20t");
  EXPECT_EQ(v.info.site_id, 0xABCDEF01u);
  EXPECT_EQ(v.info.suggested_k_um, 150000);
  EXPECT_EQ(v.info.map_slack_um, 123456);
  EXPECT_EQ(v.info.sphere_beta_um, 45678);
  // The map points into the image.
  EXPECT_EQ(v.map.geometry().nx, 4);
  EXPECT_EQ(v.map.geometry().nz, 2);
  EXPECT_EQ(v.map.geometry().origin_um, (core::Vec3Um{-100000, 0, 5}));
  EXPECT_EQ(v.map.codes(), img.data() + U32(img, off::kCodesOffset));
  EXPECT_EQ(v.map.CodeAt({3, 2, 1}), 3 * 23 + 1);
  // Links tile the spheres in order; the model points into the image too.
  ASSERT_EQ(v.model.link_count, 5u);
  EXPECT_EQ(v.model.TotalSpheres(), 1u + 2 + 3 + 1 + 2);
  EXPECT_STREQ(v.link_names[4], "bucket");
  EXPECT_EQ(v.model.links[4].mode, core::LinkMode::kSlippery);
  EXPECT_EQ(v.model.links[0].mode, core::LinkMode::kSticky);
  EXPECT_EQ(v.model.links[2].sphere_count, 3u);
  EXPECT_EQ(v.model.links[2].spheres[2].centre_um, (core::Vec3Um{200, -400, 7}));
  EXPECT_EQ(v.model.links[2].spheres[2].radius_um, 1022);
  EXPECT_EQ(reinterpret_cast<const std::uint8_t*>(v.model.links[0].spheres), img.data() + SphereRecord(img, 0));
  ASSERT_TRUE(v.has_kinematics);
  const core::ExcavatorParams k = Kinematics();
  EXPECT_EQ(v.kinematics.base_position_um, k.base_position_um);
  EXPECT_EQ(v.kinematics.base_heading, k.base_heading);
  EXPECT_EQ(v.kinematics.boom_length_um, k.boom_length_um);
  EXPECT_EQ(v.kinematics.bucket_length_um, k.bucket_length_um);
  for (std::uint32_t j = 0; j < core::kJointCount; ++j) {
    EXPECT_EQ(v.kinematics.joint_min[j], k.joint_min[j]);
    EXPECT_EQ(v.kinematics.joint_max[j], k.joint_max[j]);
    EXPECT_EQ(v.kinematics.joint_rate_max_per_s[j], k.joint_rate_max_per_s[j]);
  }
  // Any machine, for inspection tools.
  EXPECT_EQ(Parse(img, core::kAnyMachine).status, Status::kOk);
  // Trailing bytes beyond the declared size are not part of the image.
  std::vector<std::uint8_t> longer = img;
  longer.resize(img.size() + 100, 0xEE);
  EXPECT_EQ(Parse(longer).status, Status::kOk);
}

TEST(TablesImage, WithoutKinematicsAnyLinkCountIsFine) {
  tools::ImageContents c = Contents(false);
  c.links.resize(2);
  const Parsed p = Parse(tools::BuildTablesImage(c));
  ASSERT_EQ(p.status, Status::kOk) << core::ImageFaultName(p.fault);
  EXPECT_FALSE(p.view.has_kinematics);
  EXPECT_EQ(p.view.model.link_count, 2u);
}

TEST(TablesImage, TruncatedImages) {
  const std::vector<std::uint8_t> img = tools::BuildTablesImage(Contents());
  core::TablesView view{};
  ImageFault fault{};
  EXPECT_EQ(core::ParseTablesImage(nullptr, 1000, kMachineId, view, fault), Status::kDataLoss);
  EXPECT_EQ(fault, ImageFault::kTruncated);
  EXPECT_EQ(core::ParseTablesImage(img.data(), core::image::kHeaderBytes - 1, kMachineId, view, fault),
            Status::kDataLoss);
  EXPECT_EQ(fault, ImageFault::kTruncated);
  EXPECT_EQ(core::ParseTablesImage(img.data(), img.size() - 1, kMachineId, view, fault), Status::kDataLoss);
  EXPECT_EQ(fault, ImageFault::kTruncated);
  std::vector<std::uint8_t> small = img;
  SetU32(small, off::kImageSize, core::image::kHeaderBytes - 1);
  ExpectFault(small, ImageFault::kTruncated, "declared size below the header");
}

TEST(TablesImage, HeaderIdentityFaults) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  std::vector<std::uint8_t> img = good;
  img[off::kMagic] = 'X';
  FixCrc(img);
  ExpectFault(img, ImageFault::kBadMagic, "magic");
  img = good;
  SetU16(img, off::kVersion, 5);
  FixCrc(img);
  ExpectFault(img, ImageFault::kBadVersion, "version 5");
  EXPECT_EQ(Parse(img).status, Status::kUnimplemented);
  // Version 1 (no bricks) has its own fault, whose name says what to do.
  img = good;
  SetU16(img, off::kVersion, 1);
  FixCrc(img);
  ExpectFault(img, ImageFault::kFormatVersion1, "version 1");
  EXPECT_STREQ(core::ImageFaultName(ImageFault::kFormatVersion1),
               "table image format version 1 is no longer read; rebuild with stickslip-tables build");
  // Version 2 (pipes in the voxel map) too.
  img = good;
  SetU16(img, off::kVersion, 2);
  FixCrc(img);
  ExpectFault(img, ImageFault::kFormatVersion2, "version 2");
  EXPECT_NE(std::string(core::ImageFaultName(ImageFault::kFormatVersion2)).find("rebuild with stickslip-tables build"),
            std::string::npos);
  // Version 3 (the brick directory over the whole map) too.
  img = good;
  SetU16(img, off::kVersion, 3);
  FixCrc(img);
  ExpectFault(img, ImageFault::kFormatVersion3, "version 3");
  EXPECT_EQ(Parse(img).status, Status::kUnimplemented);
  EXPECT_EQ(std::string(core::ImageFaultName(ImageFault::kFormatVersion3)),
            "table image format version 3 (a brick directory over the whole map) is no longer read; rebuild with "
            "stickslip-tables build");
  img = good;
  SetU16(img, off::kHeaderSize, 64);
  FixCrc(img);
  ExpectFault(img, ImageFault::kBadHeaderSize, "header size 64");
  // CRC: one flipped code bit, or a flipped CRC field.
  img = good;
  img[U32(img, off::kCodesOffset) + 5] ^= 0x10;
  ExpectFault(img, ImageFault::kBadCrc, "flipped code bit");
  EXPECT_EQ(Parse(img).status, Status::kDataLoss);
  img = good;
  img[off::kCrc] ^= 1;
  ExpectFault(img, ImageFault::kBadCrc, "flipped CRC");
  // Another machine's tables.
  const Parsed other = Parse(good, kMachineId + 1);
  EXPECT_EQ(other.fault, ImageFault::kWrongMachine);
  EXPECT_EQ(other.status, Status::kPermissionDenied);
}

TEST(TablesImage, MisalignedInMemory) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  std::vector<std::uint8_t> buffer(good.size() + 4);
  for (std::size_t shift = 1; shift < 4; ++shift) {
    std::memcpy(buffer.data() + shift, good.data(), good.size());
    core::TablesView view{};
    ImageFault fault{};
    ASSERT_EQ(reinterpret_cast<std::uintptr_t>(buffer.data()) % 4, 0u);
    EXPECT_EQ(core::ParseTablesImage(buffer.data() + shift, good.size(), kMachineId, view, fault),
              Status::kInvalidArgument);
    EXPECT_EQ(fault, ImageFault::kMisaligned) << shift;
  }
}

TEST(TablesImage, BadSections) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  const std::uint32_t size = U32(good, off::kImageSize);
  struct Case {
    const char* what;
    std::size_t field;
    std::uint32_t value;
  };
  const Case cases[] = {
      {"links overlap the codes", off::kLinksOffset, U32(good, off::kCodesOffset)},
      {"spheres overlap the links", off::kSpheresOffset, U32(good, off::kLinksOffset) + 16},
      {"codes grow into the links", off::kCodesSize, U32(good, off::kLinksOffset) - U32(good, off::kCodesOffset) + 1},
      {"spheres outside the image", off::kSpheresOffset, size},
      {"kinematics beyond the end", off::kKinematicsOffset, size - 16},
      {"kinematics offset far out", off::kKinematicsOffset, 0xFFFFFFF0u},
      {"codes size far out", off::kCodesSize, 0xFFFFFFFFu},
      {"codes inside the header", off::kCodesOffset, 64},
      {"unaligned links", off::kLinksOffset, U32(good, off::kLinksOffset) + 4},
      {"unaligned kinematics", off::kKinematicsOffset, U32(good, off::kKinematicsOffset) + 8},
  };
  for (const Case& c : cases) {
    std::vector<std::uint8_t> img = good;
    SetU32(img, c.field, c.value);
    FixCrc(img);
    ExpectFault(img, ImageFault::kBadSection, c.what);
  }
}

TEST(TablesImage, BadMapGeometry) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  struct Case {
    const char* what;
    std::size_t field;
    std::uint32_t value;
    int width;  // 2 or 4 bytes
  };
  const Case cases[] = {
      {"nx = 0", off::kNx, 0, 2},
      {"nz = 0", off::kNz, 0, 2},
      {"sizes disagree: nz = 3 for 24 codes", off::kNz, 3, 2},
      {"sizes disagree: 23 codes", off::kCodesSize, 23, 4},
      {"no codes at all", off::kCodesSize, 0, 4},
      {"zero resolution", off::kVoxelUm, 0, 4},
      {"negative resolution", off::kVoxelUm, static_cast<std::uint32_t>(-100000), 4},
      {"zero code step", off::kCodeStepUm, 0, 4},
      {"code step above 1 m", off::kCodeStepUm, 1000001, 4},
      {"origin beyond 2000 m", off::kOriginY, static_cast<std::uint32_t>(2000000000), 4},
      {"huge dims: 4 x 65535 x 2 voxels for 24 codes", off::kNy, 65535, 2},
  };
  for (const Case& c : cases) {
    std::vector<std::uint8_t> img = good;
    if (c.width == 2) {
      SetU16(img, c.field, static_cast<std::uint16_t>(c.value));
    } else {
      SetU32(img, c.field, c.value);
    }
    FixCrc(img);
    ExpectFault(img, ImageFault::kBadMapGeometry, c.what);
  }
}

TEST(TablesImage, BadLinks) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  const std::size_t first1 = LinkRecord(good, 1) + core::image::link_offset::kFirstSphere;
  const std::size_t count4 = LinkRecord(good, 4) + core::image::link_offset::kSphereCount;
  const std::size_t mode2 = LinkRecord(good, 2) + core::image::link_offset::kMode;
  std::vector<std::uint8_t> img = good;
  SetU32(img, first1, U32(good, first1) + 1);
  FixCrc(img);
  ExpectFault(img, ImageFault::kBadLinks, "gap between links 0 and 1");
  img = good;
  SetU32(img, first1, U32(good, first1) - 1);
  FixCrc(img);
  ExpectFault(img, ImageFault::kBadLinks, "links 0 and 1 share a sphere");
  img = good;
  img[mode2] = 2;
  FixCrc(img);
  ExpectFault(img, ImageFault::kBadLinks, "mode 2");
  img = good;
  SetU32(img, count4, U32(good, count4) + 1);
  FixCrc(img);
  ExpectFault(img, ImageFault::kBadLinks, "last link runs past the sphere table");
  img = good;
  SetU32(img, count4, U32(good, count4) - 1);
  FixCrc(img);
  ExpectFault(img, ImageFault::kBadLinks, "a sphere that no link owns");
  img = good;
  SetU32(img, count4, 0xFFFFFFFFu);
  FixCrc(img);
  ExpectFault(img, ImageFault::kBadLinks, "a count near 2^32");
}

TEST(TablesImage, CapacityBeyondTheBuild) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  std::vector<std::uint8_t> img = good;
  SetU32(img, off::kLinkCount, core::kMaxLinks + 1);
  FixCrc(img);
  ExpectFault(img, ImageFault::kCapacity, "9 links");
  EXPECT_EQ(Parse(img).status, Status::kResourceExhausted);
  img = good;
  SetU32(img, off::kSphereCount, core::kMaxSpheres + 1);
  FixCrc(img);
  ExpectFault(img, ImageFault::kCapacity, "2049 spheres");
  img = good;
  SetU32(img, off::kSphereCount, 0xFFFFFFFFu);  // times 16 would wrap a uint32 section size
  FixCrc(img);
  ExpectFault(img, ImageFault::kCapacity, "2^32 - 1 spheres");
  // The writer refuses them in the first place.
  tools::ImageContents c = Contents(false);
  c.links.resize(core::kMaxLinks + 1);
  EXPECT_ANY_THROW(tools::BuildTablesImage(c));
}

TEST(TablesImage, BadSphereRadius) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  const std::size_t radius = SphereRecord(good, 3) + 12;
  for (const std::int32_t r : {0, -1, INT32_MIN, core::kMaxSphereRadiusUm + 1, INT32_MAX}) {
    std::vector<std::uint8_t> img = good;
    core::image::WriteI32(img.data() + radius, r);
    FixCrc(img);
    ExpectFault(img, ImageFault::kBadSphere, std::to_string(r).c_str());
  }
  std::vector<std::uint8_t> img = good;
  core::image::WriteI32(img.data() + radius, core::kMaxSphereRadiusUm);
  FixCrc(img);
  EXPECT_EQ(Parse(img).status, Status::kOk);
}

TEST(TablesImage, BadKinematics) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  std::vector<std::uint8_t> img = good;
  SetU32(img, off::kKinematicsSize, core::image::kKinematicsBytes - 4);
  FixCrc(img);
  ExpectFault(img, ImageFault::kBadKinematics, "84-byte kinematics");
  // Kinematics need the excavator's five links.
  tools::ImageContents c = Contents();
  c.links.pop_back();
  ExpectFault(tools::BuildTablesImage(c), ImageFault::kBadKinematics, "4 links with kinematics");
}

// One field of a valid image changed, the CRC made valid again: the parser
// must refuse exactly that field, with its own reason and offset.
struct FieldCase {
  std::string what;
  std::size_t at;
  std::int64_t value;  // written as 4 bytes, or 1 / 2 with width
  ImageFault fault;
  int width = 4;
  std::size_t field = SIZE_MAX;  // where the refused field starts, if not at `at`
};

void ExpectFieldRefused(const std::vector<std::uint8_t>& good, const FieldCase& c) {
  std::vector<std::uint8_t> img = good;
  if (c.width == 1) {
    img[c.at] = static_cast<std::uint8_t>(c.value);
  } else if (c.width == 2) {
    SetU16(img, c.at, static_cast<std::uint16_t>(c.value));
  } else {
    SetU32(img, c.at, static_cast<std::uint32_t>(c.value));
  }
  FixCrc(img);
  ExpectFault(img, c.fault, c.what.c_str());
  core::TablesView view{};
  ImageFault fault{};
  std::uint32_t at = 0;
  core::ParseTablesImage(img.data(), img.size(), kMachineId, view, fault, at);
  EXPECT_EQ(at, c.field != SIZE_MAX ? c.field : c.at) << c.what << ": refused at the wrong field";
}

void ExpectFieldAccepted(const std::vector<std::uint8_t>& good, std::size_t at, std::int64_t value,
                         const std::string& what) {
  std::vector<std::uint8_t> img = good;
  SetU32(img, at, static_cast<std::uint32_t>(value));
  FixCrc(img);
  const Parsed p = Parse(img);
  EXPECT_EQ(p.status, Status::kOk) << what << ": " << core::ImageFaultName(p.fault);
}

constexpr std::int64_t kM = 1000000;  // µm per metre

TEST(TablesImageFields, HeaderFlagsReservedAndNames) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  const std::size_t link1 = LinkRecord(good, 1);
  const FieldCase cases[] = {
      {"flags 1", off::kFlags, 1, ImageFault::kFlagsNonzero},
      {"flags high bit", off::kFlags, 0x80000000ll, ImageFault::kFlagsNonzero},
      {"reserved bytes 54..55", off::kReserved54, 0x0100, ImageFault::kReservedNonzero, 2},
      {"reserved bytes 146..147", off::kReserved146, 0x0100, ImageFault::kReservedNonzero, 2},
      {"machine name: a control character", off::kMachineName + 3, '\n', ImageFault::kBadName, 1, off::kMachineName},
      {"machine name: a byte after its NUL padding", off::kMachineName + 22, 'x', ImageFault::kBadName, 1,
       off::kMachineName},
      {"link name: DEL", link1 + 1, 0x7F, ImageFault::kBadName, 1, link1},
      {"link name: a byte after its NUL padding", link1 + 15, 'y', ImageFault::kBadName, 1, link1},
      {"link pad byte 25", link1 + 25, 1, ImageFault::kReservedNonzero, 1},
      {"link pad byte 27", link1 + 27, 0x80, ImageFault::kReservedNonzero, 1, link1 + 25},
      {"link reserved u32", link1 + 28, 0x01000000, ImageFault::kReservedNonzero, 4, link1 + 25},
  };
  for (const FieldCase& c : cases) ExpectFieldRefused(good, c);
}

// The utilities' section: records decoded as written, every field in range.
TEST(TablesImageFields, UtilityRecords) {
  tools::ImageContents c = Contents();
  c.utilities = {{{1000, -2000, 3000}, {4000000, 5000, -600000}, 150000},
                 {{-268435456, 0, 0}, {0, 268435456, -1}, 10000000}};
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(c);
  const Parsed p = Parse(good);
  ASSERT_EQ(p.status, Status::kOk) << core::ImageFaultName(p.fault);
  ASSERT_EQ(p.view.info.utility_count, 2u);
  for (std::uint32_t i = 0; i < 2; ++i) {
    const core::CapsuleUm got = core::UtilityCapsuleAt(p.view, i);
    EXPECT_EQ(got.a_um, c.utilities[i].a_um);
    EXPECT_EQ(got.b_um, c.utilities[i].b_um);
    EXPECT_EQ(got.radius_um, c.utilities[i].radius_um);
  }
  const std::size_t rec = U32(good, off::kUtilitiesOffset);
  ASSERT_GT(rec, 0u);
  EXPECT_EQ(rec % core::image::kSectionAlign, 0u);
  const FieldCase cases[] = {
      {"an end beyond 2^28 um", rec + 4, 268435457, ImageFault::kBadUtility, 4, rec},
      {"an end below -2^28 um", rec + 32 + 20, -268435457, ImageFault::kBadUtility, 4, rec + 32},
      {"radius 0", rec + 24, 0, ImageFault::kBadUtility, 4, rec},
      {"radius negative", rec + 24, -1, ImageFault::kBadUtility, 4, rec},
      {"radius above 10 m", rec + 32 + 24, 10000001, ImageFault::kBadUtility, 4, rec + 32},
      {"reserved word", rec + 28, 1, ImageFault::kBadUtility, 4, rec + 28},
      {"count above 64", off::kUtilityCount, 65, ImageFault::kBadUtility},
      {"count beyond the image", off::kUtilityCount, 60, ImageFault::kBadSection, 4, off::kUtilitiesOffset},
      {"unaligned section", off::kUtilitiesOffset, static_cast<std::int64_t>(rec + 4), ImageFault::kBadSection},
      {"section over the codes", off::kUtilitiesOffset, core::image::kHeaderBytes, ImageFault::kBadSection},
  };
  for (const FieldCase& fc : cases) ExpectFieldRefused(good, fc);
  // Without utilities both fields are 0 and the view has none.
  const Parsed none = Parse(tools::BuildTablesImage(Contents()));
  EXPECT_EQ(none.view.info.utility_count, 0u);
  EXPECT_EQ(none.view.utility_records, nullptr);
  EXPECT_EQ(core::UtilityCapsuleAt(none.view, 0).radius_um, 0);
}

TEST(TablesImageFields, EmptySectionOffsets) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents(false));
  ASSERT_EQ(U32(good, off::kKinematicsSize), 0u);
  ExpectFieldRefused(good, {"no kinematics, offset beyond the image", off::kKinematicsOffset,
                            U32(good, off::kImageSize) + 16, ImageFault::kBadSection});
  ExpectFieldRefused(good, {"no kinematics, unaligned offset", off::kKinematicsOffset, 132, ImageFault::kBadSection});
}

TEST(TablesImageFields, MeasuredValues) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  const std::int64_t delta = 10000;  // Contents()' code step
  const FieldCase cases[] = {
      {"suggested k negative", off::kSuggestedKUm, -100000, ImageFault::kSuggestedKOutOfRange},
      {"suggested k -1", off::kSuggestedKUm, -1, ImageFault::kSuggestedKOutOfRange},
      {"suggested k below 1 mm", off::kSuggestedKUm, 999, ImageFault::kSuggestedKOutOfRange},
      {"suggested k above 5 m", off::kSuggestedKUm, 5 * kM + 1, ImageFault::kSuggestedKOutOfRange},
      {"map slack negative", off::kMapSlackUm, -1, ImageFault::kMapSlackOutOfRange},
      {"map slack above 255 code steps", off::kMapSlackUm, 255 * delta + 1, ImageFault::kMapSlackOutOfRange},
      {"beta negative", off::kSphereBetaUm, -1, ImageFault::kSphereBetaOutOfRange},
      {"beta above 10 m", off::kSphereBetaUm, 10 * kM + 1, ImageFault::kSphereBetaOutOfRange},
  };
  for (const FieldCase& c : cases) ExpectFieldRefused(good, c);
  // The limits themselves are accepted.
  ExpectFieldAccepted(good, off::kSuggestedKUm, 0, "no suggested k");
  ExpectFieldAccepted(good, off::kSuggestedKUm, 1000, "suggested k 1 mm");
  ExpectFieldAccepted(good, off::kSuggestedKUm, 5 * kM, "suggested k 5 m");
  ExpectFieldAccepted(good, off::kMapSlackUm, 0, "slack 0");
  ExpectFieldAccepted(good, off::kMapSlackUm, 255 * delta, "slack 255 steps");
  ExpectFieldAccepted(good, off::kSphereBetaUm, 10 * kM, "beta 10 m");
}

TEST(TablesImageFields, ALinkWithoutSpheresIsRefused) {
  // Link 1 gives its one sphere to link 0: the table still tiles, but link 1
  // would never be checked.
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  std::vector<std::uint8_t> img = good;
  const std::size_t link0 = LinkRecord(img, 0), link1 = LinkRecord(img, 1);
  SetU32(img, link0 + core::image::link_offset::kSphereCount,
         U32(img, link0 + core::image::link_offset::kSphereCount) + 1);
  SetU32(img, link1 + core::image::link_offset::kFirstSphere,
         U32(img, link1 + core::image::link_offset::kFirstSphere) + 1);
  FixCrc(img);
  ExpectFieldRefused(img, {"link 1 with 0 spheres", link1 + core::image::link_offset::kSphereCount, 0,
                           ImageFault::kLinkWithoutSpheres});
  // Also when the writer is handed an empty link, and without kinematics.
  tools::ImageContents c = Contents(false);
  c.links[2].spheres.clear();
  try {
    ExpectFault(tools::BuildTablesImage(c), ImageFault::kLinkWithoutSpheres, "writer: empty link 2");
  } catch (const std::exception&) {
    SUCCEED() << "the writer refuses it in the first place";
  }
}

TEST(TablesImageFields, SphereCentres) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  const std::size_t s4 = SphereRecord(good, 4);
  const FieldCase cases[] = {
      {"x above 50 m", SphereRecord(good, 0), 50 * kM + 1, ImageFault::kSphereCentreOutOfRange},
      {"y below -50 m", s4 + 4, -50 * kM - 1, ImageFault::kSphereCentreOutOfRange},
      {"z at INT32_MIN", s4 + 8, INT32_MIN, ImageFault::kSphereCentreOutOfRange},
      {"z at INT32_MAX", SphereRecord(good, 8) + 8, INT32_MAX, ImageFault::kSphereCentreOutOfRange},
  };
  for (const FieldCase& c : cases) ExpectFieldRefused(good, c);
  ExpectFieldAccepted(good, s4 + 4, -50 * kM, "y at -50 m");
  ExpectFieldAccepted(good, s4, 50 * kM, "x at 50 m");
}

TEST(TablesImageFields, EveryKinematicsField) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  const std::uint32_t kin = U32(good, off::kKinematicsOffset);
  auto field = [&](int index) { return std::size_t{kin} + 4 * static_cast<std::size_t>(index); };
  const ImageFault range = ImageFault::kKinematicsOutOfRange;
  std::vector<FieldCase> cases = {
      {"base x above 1000 m", field(0), 1000 * kM + 1, range},
      {"base y below -1000 m", field(1), -1000 * kM - 1, range},
      {"base z at INT32_MIN", field(2), INT32_MIN, range},
      {"swing height above 10 m", field(4), 10 * kM + 1, range},
      {"swing height below -10 m", field(4), -10 * kM - 1, range},
      {"boom foot x above 10 m", field(5), 10 * kM + 1, range},
      {"boom foot z below -10 m", field(6), -10 * kM - 1, range},
      {"a 2147 m boom", field(7), INT32_MAX, range},
      {"boom length 0", field(7), 0, range},
      {"boom above 30 m", field(7), 30 * kM + 1, range},
      {"stick length negative", field(8), -1, range},
      {"stick above 30 m", field(8), 30 * kM + 1, range},
      {"bucket length 0", field(9), 0, range},
      {"bucket above 30 m", field(9), 30 * kM + 1, range},
  };
  const char* joints[4] = {"swing", "boom", "stick", "bucket"};
  for (int j = 0; j < 4; ++j) {
    const std::string name = joints[j];
    cases.push_back({name + " min above max", field(10 + j), core::AngleFromMillidegrees(90000).raw,
                     ImageFault::kJointLimitsInverted});
    cases.push_back({name + " rate 0", field(18 + j), 0, ImageFault::kJointRateOutOfRange});
    cases.push_back({name + " rate negative", field(18 + j), -5, ImageFault::kJointRateOutOfRange});
    cases.push_back({name + " rate INT32_MIN", field(18 + j), INT32_MIN, ImageFault::kJointRateOutOfRange});
  }
  // A maximum below the minimum is reported at the minimum's field.
  std::vector<std::uint8_t> img = good;
  core::image::WriteI32(img.data() + field(17), core::AngleFromMillidegrees(-90000).raw);
  FixCrc(img);
  ExpectFault(img, ImageFault::kJointLimitsInverted, "bucket max below min");
  for (const FieldCase& c : cases) ExpectFieldRefused(good, c);
  // The limits themselves are accepted, and so is any heading.
  ExpectFieldAccepted(good, field(0), -1000 * kM, "base x at -1000 m");
  ExpectFieldAccepted(good, field(3), INT32_MIN, "heading -180 deg");
  ExpectFieldAccepted(good, field(4), 10 * kM, "swing height 10 m");
  ExpectFieldAccepted(good, field(7), 30 * kM, "boom 30 m");
  ExpectFieldAccepted(good, field(9), 1, "bucket 1 um");
  ExpectFieldAccepted(good, field(18), INT32_MAX, "swing rate just under 180 deg/s");
}

TEST(TablesImage, FaultNamesAndStatuses) {
  std::set<std::string> names;
  for (int f = 0; f <= static_cast<int>(core::kLastImageFault); ++f) {
    const auto fault = static_cast<ImageFault>(f);
    const std::string name = core::ImageFaultName(fault);
    EXPECT_NE(name, "unknown") << f;
    names.insert(name);
    EXPECT_EQ(core::ImageFaultStatus(fault) == Status::kOk, fault == ImageFault::kNone) << f;
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(core::kLastImageFault) + 1);  // all distinct
  EXPECT_EQ(core::ImageFaultStatus(ImageFault::kTruncated), Status::kDataLoss);
  EXPECT_EQ(core::ImageFaultStatus(ImageFault::kBadCrc), Status::kDataLoss);
  EXPECT_EQ(core::ImageFaultStatus(ImageFault::kBadVersion), Status::kUnimplemented);
  EXPECT_EQ(core::ImageFaultStatus(ImageFault::kWrongMachine), Status::kPermissionDenied);
  EXPECT_EQ(core::ImageFaultStatus(ImageFault::kCapacity), Status::kResourceExhausted);
  EXPECT_EQ(core::ImageFaultStatus(ImageFault::kBadMapGeometry), Status::kInvalidArgument);
  for (int s = 0; s <= static_cast<int>(Status::kPermissionDenied); ++s) {
    EXPECT_STRNE(core::StatusName(static_cast<Status>(s)), "unknown");
  }
}

TEST(TablesImage, RandomCorruptionNeverCrashes) {
  // Flip random header and body bytes, fix the CRC so the deep checks run,
  // and parse: every outcome is a status, never undefined behaviour (ASan
  // and UBSan watch), and an accepted image only points inside itself.
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  std::mt19937_64 rng(0xA1u);
  int accepted = 0;
  std::set<ImageFault> seen;
  for (int n = 0; n < 20000; ++n) {
    std::vector<std::uint8_t> img = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f) {
      // Mostly the header, where the structure lives.
      const std::size_t at = (rng() % 4 != 0) ? rng() % core::image::kHeaderBytes : rng() % img.size();
      img[at] = static_cast<std::uint8_t>(rng());
    }
    if (rng() % 8 != 0) FixCrc(img);
    const Parsed p = Parse(img);
    seen.insert(p.fault);
    ASSERT_EQ(p.status, core::ImageFaultStatus(p.fault));
    if (p.status != Status::kOk) continue;
    ++accepted;
    const std::uint8_t* begin = img.data();
    const std::uint8_t* end = img.data() + p.view.info.image_bytes;
    ASSERT_GE(p.view.map.codes(), begin);
    ASSERT_LE(p.view.map.codes() + p.view.map.voxel_count(), end);
    for (std::uint32_t l = 0; l < p.view.model.link_count; ++l) {
      const auto* s = reinterpret_cast<const std::uint8_t*>(p.view.model.links[l].spheres);
      if (p.view.model.links[l].sphere_count == 0) continue;
      ASSERT_GE(s, begin);
      ASSERT_LE(s + 16 * std::size_t{p.view.model.links[l].sphere_count}, end);
    }
  }
  EXPECT_GT(accepted, 100);     // harmless flips (names, reserved bytes) still parse
  EXPECT_GE(seen.size(), 10u);  // and most faults were reached
}

}  // namespace
