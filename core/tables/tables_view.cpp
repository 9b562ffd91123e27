#include "core/tables/tables_view.hpp"

#include "core/tables/brick_section.hpp"
#include "core/tables/utility_section.hpp"
#include "core/tables/crc32.hpp"

namespace core {
namespace image {

std::uint32_t ComputeImageCrc(const std::uint8_t* image, std::size_t size) {
  constexpr std::uint8_t kZeros[4] = {0, 0, 0, 0};
  std::uint32_t crc = kCrc32Init;
  crc = Crc32Update(crc, image, offset::kCrc);
  crc = Crc32Update(crc, kZeros, 4);
  crc = Crc32Update(crc, image + offset::kCrc + 4, size - (offset::kCrc + 4));
  return Crc32Finish(crc);
}

}  // namespace image

namespace {

using image::ReadI32;
using image::ReadU16;
using image::ReadU32;

struct Section {
  std::uint32_t offset;
  std::uint32_t size;
};

bool SectionFits(const Section& s, std::uint32_t image_bytes) {
  if (s.offset < image::kHeaderBytes || s.offset % image::kSectionAlign != 0) return false;
  return std::uint64_t{s.offset} + s.size <= image_bytes;
}

bool Overlap(const Section& a, const Section& b) {
  if (a.size == 0 || b.size == 0) return false;
  return std::uint64_t{a.offset} < std::uint64_t{b.offset} + b.size &&
         std::uint64_t{b.offset} < std::uint64_t{a.offset} + a.size;
}

// Where a refusal is reported: the reason and the offending field's offset.
struct Refusal {
  ImageFault& fault;
  std::uint32_t& at;
};

Status Fail(const Refusal& r, ImageFault why, std::size_t at = 0) {
  r.fault = why;
  r.at = static_cast<std::uint32_t>(at);
  return ImageFaultStatus(why);
}

bool InRange(std::int32_t v, std::int32_t lo, std::int32_t hi) { return v >= lo && v <= hi; }
bool WithinMagnitude(std::int32_t v, std::int32_t limit) { return InRange(v, -limit, limit); }

// NUL-padded text: no control character before the first NUL, only NULs after.
bool NameValid(const std::uint8_t* src, std::uint32_t n) {
  std::uint32_t i = 0;
  for (; i < n && src[i] != 0; ++i) {
    if (src[i] < 0x20 || src[i] == 0x7F) return false;
  }
  for (; i < n; ++i) {
    if (src[i] != 0) return false;
  }
  return true;
}

bool AllZero(const std::uint8_t* p, std::uint32_t n) {
  for (std::uint32_t i = 0; i < n; ++i) {
    if (p[i] != 0) return false;
  }
  return true;
}

void CopyName(const std::uint8_t* src, std::uint32_t n, char* dst) {
  std::uint32_t i = 0;
  for (; i < n && src[i] != 0; ++i) dst[i] = static_cast<char>(src[i]);
  for (; i <= n; ++i) dst[i] = '\0';
}

}  // namespace

const char* ImageFaultName(ImageFault fault) {
  switch (fault) {
    case ImageFault::kNone: return "none";
    case ImageFault::kTruncated: return "truncated: fewer bytes than the header declares";
    case ImageFault::kBadMagic: return "bad magic: not a Stickslip table image";
    case ImageFault::kBadVersion: return "unsupported format version";
    case ImageFault::kBadHeaderSize: return "bad header size";
    case ImageFault::kBadCrc: return "CRC-32 mismatch: the image is corrupted";
    case ImageFault::kWrongMachine: return "machine identity mismatch: tables built for another machine";
    case ImageFault::kMisaligned: return "image not 4-byte aligned in memory";
    case ImageFault::kBadSection: return "a section lies outside the image, overlaps or is unaligned";
    case ImageFault::kBadMapGeometry: return "voxel map geometry rejected (dims, resolution, step or extent)";
    case ImageFault::kBadLinks: return "link table inconsistent with the sphere table";
    case ImageFault::kCapacity: return "more links or spheres than this build can hold";
    case ImageFault::kBadSphere: return "a sphere radius is not positive or exceeds the limit";
    case ImageFault::kBadKinematics: return "kinematics section invalid";
    case ImageFault::kFlagsNonzero: return "flags_nonzero: the header's flags must be 0 (version 1 defines none)";
    case ImageFault::kReservedNonzero: return "reserved_nonzero: a reserved header or link-record field is not 0";
    case ImageFault::kBadName:
      return "name_invalid: a machine or link name holds a control character or bytes after its NUL padding";
    case ImageFault::kSuggestedKOutOfRange: return "suggested_k_out_of_range: expected 0 (none) or 1 mm .. 5 m";
    case ImageFault::kMapSlackOutOfRange: return "map_slack_out_of_range: expected 0 .. 255 code steps";
    case ImageFault::kSphereBetaOutOfRange: return "sphere_beta_out_of_range: expected 0 .. 10 m";
    case ImageFault::kLinkWithoutSpheres:
      return "link_without_spheres: every link needs at least one sphere, or it is never checked";
    case ImageFault::kSphereCentreOutOfRange:
      return "sphere_centre_out_of_range: expected |x|, |y|, |z| <= 50 m in the link frame";
    case ImageFault::kKinematicsOutOfRange:
      return "kinematics_out_of_range: expected lengths 0 < L <= 30 m, offsets |v| <= 10 m, base |v| <= 1000 m";
    case ImageFault::kJointLimitsInverted: return "joint_limits_inverted: a joint's minimum lies above its maximum";
    case ImageFault::kJointRateOutOfRange: return "joint_rate_out_of_range: expected 0 < rate < 180 deg/s";
    case ImageFault::kFormatVersion1:
      return "table image format version 1 is no longer read; rebuild with stickslip-tables build";
    case ImageFault::kBadBricks:
      return "bad_bricks: brick subdivision, fine code step, fine slack, directory box, section size or a brick "
             "index out of range";
    case ImageFault::kFormatVersion2:
      return "table image format version 2 (pipes in the voxel map, not sticky) is no longer read; rebuild with "
             "stickslip-tables build";
    case ImageFault::kBadUtility:
      return "bad_utility: a utility capsule needs ends within +-268 m, a radius of 0 < r <= 10 m and its reserved "
             "word 0, and at most 64 capsules";
    case ImageFault::kFormatVersion3:
      return "table image format version 3 (a brick directory over the whole map) is no longer read; rebuild with "
             "stickslip-tables build";
  }
  return "unknown";
}

Status ImageFaultStatus(ImageFault fault) {
  switch (fault) {
    case ImageFault::kNone: return Status::kOk;
    case ImageFault::kTruncated:
    case ImageFault::kBadCrc: return Status::kDataLoss;
    case ImageFault::kBadVersion:
    case ImageFault::kFormatVersion1:
    case ImageFault::kFormatVersion2:
    case ImageFault::kFormatVersion3: return Status::kUnimplemented;
    case ImageFault::kWrongMachine: return Status::kPermissionDenied;
    case ImageFault::kCapacity: return Status::kResourceExhausted;
    case ImageFault::kSuggestedKOutOfRange:
    case ImageFault::kMapSlackOutOfRange:
    case ImageFault::kSphereBetaOutOfRange:
    case ImageFault::kSphereCentreOutOfRange:
    case ImageFault::kKinematicsOutOfRange:
    case ImageFault::kJointRateOutOfRange: return Status::kOutOfRange;
    case ImageFault::kMisaligned:
    case ImageFault::kBadMagic:
    case ImageFault::kBadHeaderSize:
    case ImageFault::kBadSection:
    case ImageFault::kBadMapGeometry:
    case ImageFault::kBadLinks:
    case ImageFault::kBadSphere:
    case ImageFault::kBadKinematics:
    case ImageFault::kFlagsNonzero:
    case ImageFault::kReservedNonzero:
    case ImageFault::kBadName:
    case ImageFault::kLinkWithoutSpheres:
    case ImageFault::kBadBricks:
    case ImageFault::kBadUtility:
    case ImageFault::kJointLimitsInverted: return Status::kInvalidArgument;
  }
  return Status::kInvalidArgument;
}

namespace {

// Flags, reserved bytes and names: the header fields that carry no number.
Status CheckHeaderText(const std::uint8_t* img, const Refusal& r) {
  if (ReadU32(img + image::offset::kFlags) != 0) return Fail(r, ImageFault::kFlagsNonzero, image::offset::kFlags);
  if (ReadU16(img + image::offset::kReserved54) != 0) {
    return Fail(r, ImageFault::kReservedNonzero, image::offset::kReserved54);
  }
  if (ReadU16(img + image::offset::kReserved146) != 0) {
    return Fail(r, ImageFault::kReservedNonzero, image::offset::kReserved146);
  }
  if (!NameValid(img + image::offset::kMachineName, image::kMachineNameBytes)) {
    return Fail(r, ImageFault::kBadName, image::offset::kMachineName);
  }
  return Status::kOk;
}

// What the generator measured: ranges that keep them meaningful.
Status CheckMeasured(const TablesInfo& info, const VoxelGridGeometry& g, const Refusal& r) {
  if (info.suggested_k_um != 0 && !InRange(info.suggested_k_um, image::kMinSuggestedKUm, image::kMaxSuggestedKUm)) {
    return Fail(r, ImageFault::kSuggestedKOutOfRange, image::offset::kSuggestedKUm);
  }
  // No code can lie further below the (saturated) distance than all its
  // steps: kCodeMax * δ <= 255 m, so the product fits.
  if (!InRange(info.map_slack_um, 0, kCodeMax * g.code_step_um)) {
    return Fail(r, ImageFault::kMapSlackOutOfRange, image::offset::kMapSlackUm);
  }
  if (!InRange(info.sphere_beta_um, 0, image::kMaxSphereBetaUm)) {
    return Fail(r, ImageFault::kSphereBetaOutOfRange, image::offset::kSphereBetaUm);
  }
  return Status::kOk;
}

// The kinematics record, field by field (offsets: ExcavatorParams order).
Status ParseKinematics(const std::uint8_t* k, std::uint32_t at, ExcavatorParams& p, const Refusal& r) {
  std::int32_t f[image::kKinematicsBytes / 4];
  for (std::size_t i = 0; i < image::kKinematicsBytes / 4; ++i) f[i] = ReadI32(k + 4 * i);
  auto field_at = [at](std::uint32_t index) { return std::size_t{at} + std::size_t{4} * index; };
  for (std::uint32_t i = 0; i < 3; ++i) {
    if (!WithinMagnitude(f[i], image::kMaxBasePositionUm))
      return Fail(r, ImageFault::kKinematicsOutOfRange, field_at(i));
  }
  // f[3], the base heading: every binary angle is a heading.
  for (std::uint32_t i = 4; i < 7; ++i) {
    if (!WithinMagnitude(f[i], image::kMaxBoomOffsetUm)) return Fail(r, ImageFault::kKinematicsOutOfRange, field_at(i));
  }
  for (std::uint32_t i = 7; i < 10; ++i) {
    if (!InRange(f[i], 1, image::kMaxLinkLengthUm)) return Fail(r, ImageFault::kKinematicsOutOfRange, field_at(i));
  }
  for (std::uint32_t j = 0; j < kJointCount; ++j) {
    if (f[10 + j] > f[14 + j]) return Fail(r, ImageFault::kJointLimitsInverted, field_at(10 + j));
    if (!InRange(f[18 + j], 1, image::kMaxJointRatePerS)) {
      return Fail(r, ImageFault::kJointRateOutOfRange, field_at(18 + j));
    }
  }
  p.base_position_um = {f[0], f[1], f[2]};
  p.base_heading = {f[3]};
  p.swing_height_um = f[4];
  p.boom_foot_x_um = f[5];
  p.boom_foot_z_um = f[6];
  p.boom_length_um = f[7];
  p.stick_length_um = f[8];
  p.bucket_length_um = f[9];
  for (std::uint32_t j = 0; j < kJointCount; ++j) {
    p.joint_min[j] = {f[10 + j]};
    p.joint_max[j] = {f[14 + j]};
    p.joint_rate_max_per_s[j] = {f[18 + j]};
  }
  return Status::kOk;
}

// The frame around the content: magic, version, sizes, CRC, machine and
// alignment, then the header's text fields. Sets the image's size.
Status CheckFrame(const std::uint8_t* img, std::size_t available, std::uint32_t expected_machine_id,
                  std::uint32_t& size, const Refusal& r) {
  if (img == nullptr || available < image::kHeaderBytes) return Fail(r, ImageFault::kTruncated);
  if (ReadU32(img + image::offset::kMagic) != image::kMagic)
    return Fail(r, ImageFault::kBadMagic, image::offset::kMagic);
  const std::uint16_t version = ReadU16(img + image::offset::kVersion);
  if (version == image::kFormatVersionWithoutBricks) {
    return Fail(r, ImageFault::kFormatVersion1, image::offset::kVersion);
  }
  if (version == image::kFormatVersionWithoutUtilities) {
    return Fail(r, ImageFault::kFormatVersion2, image::offset::kVersion);
  }
  if (version == image::kFormatVersionWholeDirectory) {
    return Fail(r, ImageFault::kFormatVersion3, image::offset::kVersion);
  }
  if (version != image::kFormatVersion) return Fail(r, ImageFault::kBadVersion, image::offset::kVersion);
  if (ReadU16(img + image::offset::kHeaderSize) != image::kHeaderBytes) {
    return Fail(r, ImageFault::kBadHeaderSize, image::offset::kHeaderSize);
  }
  size = ReadU32(img + image::offset::kImageSize);
  if (size < image::kHeaderBytes || size > available) return Fail(r, ImageFault::kTruncated, image::offset::kImageSize);
  if (image::ComputeImageCrc(img, size) != ReadU32(img + image::offset::kCrc)) return Fail(r, ImageFault::kBadCrc);
  const std::uint32_t machine_id = ReadU32(img + image::offset::kMachineId);
  if (expected_machine_id != kAnyMachine && machine_id != expected_machine_id) {
    return Fail(r, ImageFault::kWrongMachine, image::offset::kMachineId);
  }
  if (reinterpret_cast<std::uintptr_t>(img) % 4 != 0) return Fail(r, ImageFault::kMisaligned);
  return CheckHeaderText(img, r);
}

void ReadInfo(const std::uint8_t* img, std::uint32_t size, TablesInfo& info) {
  info.format_version = image::kFormatVersion;
  info.image_bytes = size;
  info.crc32 = ReadU32(img + image::offset::kCrc);
  info.machine_id = ReadU32(img + image::offset::kMachineId);
  CopyName(img + image::offset::kMachineName, image::kMachineNameBytes, info.machine_name);
  info.site_id = ReadU32(img + image::offset::kSiteId);
  info.suggested_k_um = ReadI32(img + image::offset::kSuggestedKUm);
  info.map_slack_um = ReadI32(img + image::offset::kMapSlackUm);
  info.sphere_beta_um = ReadI32(img + image::offset::kSphereBetaUm);
  info.fine_slack_um = ReadI32(img + image::offset::kFineSlackUm);
  info.brick_count = ReadU32(img + image::offset::kBrickCount);
  info.brick_table_count = ReadU32(img + image::offset::kBrickTableCount);
  info.brick_bytes = ReadU32(img + image::offset::kBricksSize);
  info.utility_count = ReadU32(img + image::offset::kUtilityCount);
}

// The four sections and their record counts, each inside the image, aligned
// and disjoint.
struct Sections {
  Section codes, links, spheres, kinematics, bricks, utilities;
  std::uint32_t link_count, sphere_count, utility_count;
};

Status ReadSections(const std::uint8_t* img, std::uint32_t size, Sections& s, const Refusal& r) {
  s.codes = {ReadU32(img + image::offset::kCodesOffset), ReadU32(img + image::offset::kCodesSize)};
  s.link_count = ReadU32(img + image::offset::kLinkCount);
  s.sphere_count = ReadU32(img + image::offset::kSphereCount);
  if (s.link_count > kMaxLinks) return Fail(r, ImageFault::kCapacity, image::offset::kLinkCount);
  if (s.sphere_count > kMaxSpheres) return Fail(r, ImageFault::kCapacity, image::offset::kSphereCount);
  s.utility_count = ReadU32(img + image::offset::kUtilityCount);
  if (s.utility_count > kMaxUtilityCapsules) return Fail(r, ImageFault::kBadUtility, image::offset::kUtilityCount);
  s.links = {ReadU32(img + image::offset::kLinksOffset), s.link_count * image::kLinkRecordBytes};
  s.spheres = {ReadU32(img + image::offset::kSpheresOffset), s.sphere_count * image::kSphereRecordBytes};
  s.kinematics = {ReadU32(img + image::offset::kKinematicsOffset), ReadU32(img + image::offset::kKinematicsSize)};
  s.bricks = {ReadU32(img + image::offset::kBricksOffset), ReadU32(img + image::offset::kBricksSize)};
  s.utilities = {ReadU32(img + image::offset::kUtilitiesOffset), s.utility_count * image::kUtilityRecordBytes};
  constexpr int kSections = 6;
  const Section all[kSections] = {s.codes, s.links, s.spheres, s.kinematics, s.bricks, s.utilities};
  constexpr std::size_t kOffsetField[kSections] = {image::offset::kCodesOffset,   image::offset::kLinksOffset,
                                                   image::offset::kSpheresOffset, image::offset::kKinematicsOffset,
                                                   image::offset::kBricksOffset,  image::offset::kUtilitiesOffset};
  for (int a = 0; a < kSections; ++a) {
    // An empty section's offset is 0 or a place inside the image.
    const bool placed = all[a].size != 0 || all[a].offset != 0;
    if (placed && !SectionFits(all[a], size)) return Fail(r, ImageFault::kBadSection, kOffsetField[a]);
    for (int b = a + 1; b < kSections; ++b) {
      if (Overlap(all[a], all[b])) return Fail(r, ImageFault::kBadSection, kOffsetField[b]);
    }
  }
  return Status::kOk;
}

Status ReadMap(const std::uint8_t* img, const Section& codes, const TablesInfo& info, VoxelMapView& map,
               const Refusal& r) {
  VoxelGridGeometry g{};
  g.nx = ReadU16(img + image::offset::kNx);
  g.ny = ReadU16(img + image::offset::kNy);
  g.nz = ReadU16(img + image::offset::kNz);
  g.origin_um = {ReadI32(img + image::offset::kOriginX), ReadI32(img + image::offset::kOriginY),
                 ReadI32(img + image::offset::kOriginZ)};
  g.voxel_um = ReadI32(img + image::offset::kVoxelUm);
  g.code_step_um = ReadI32(img + image::offset::kCodeStepUm);
  if (codes.size == 0) return Fail(r, ImageFault::kBadMapGeometry, image::offset::kCodesSize);
  const Result<VoxelMapView> created = VoxelMapView::Create(g, img + codes.offset, codes.size);
  if (!created.ok()) return Fail(r, ImageFault::kBadMapGeometry, image::offset::kNx);
  map = created.value();
  return CheckMeasured(info, g, r);
}

Status ReadBricks(const std::uint8_t* img, const Section& bricks, VoxelMapView& map, const Refusal& r) {
  std::uint32_t at = 0;
  const ImageFault why = ReadBrickSection(img, bricks.offset, bricks.size, map, at);
  return why == ImageFault::kNone ? Status::kOk : Fail(r, why, at);
}

// The link records: names, reserved bytes, and a tiling of the sphere table
// in order, so each sphere has exactly one owner.
Status ReadLinks(const std::uint8_t* img, const Sections& s, TablesView& out, const Refusal& r) {
  // Sphere records are four LE int32, exactly SphereUm's layout on the
  // little-endian targets we build for, so the model points into the image.
  static_assert(sizeof(SphereUm) == image::kSphereRecordBytes, "sphere record layout");
  const auto* sphere_table = reinterpret_cast<const SphereUm*>(img + s.spheres.offset);
  std::uint32_t next_sphere = 0;
  out.model.link_count = s.link_count;
  for (std::uint32_t l = 0; l < s.link_count; ++l) {
    const std::uint32_t rec_at = s.links.offset + l * image::kLinkRecordBytes;
    const std::uint8_t* rec = img + rec_at;
    const std::uint32_t first = ReadU32(rec + image::link_offset::kFirstSphere);
    const std::uint32_t count = ReadU32(rec + image::link_offset::kSphereCount);
    const std::uint8_t mode = rec[image::link_offset::kMode];
    if (!NameValid(rec + image::link_offset::kName, image::kLinkNameBytes)) {
      return Fail(r, ImageFault::kBadName, rec_at + image::link_offset::kName);
    }
    // Bytes 25..31: three pad bytes after the mode and a reserved u32.
    if (!AllZero(rec + image::link_offset::kMode + 1, image::kLinkRecordBytes - image::link_offset::kMode - 1)) {
      return Fail(r, ImageFault::kReservedNonzero, rec_at + image::link_offset::kMode + 1);
    }
    if (count == 0) return Fail(r, ImageFault::kLinkWithoutSpheres, rec_at + image::link_offset::kSphereCount);
    if (first != next_sphere || count > s.sphere_count - next_sphere || mode > 1) {
      return Fail(r, ImageFault::kBadLinks, rec_at + image::link_offset::kFirstSphere);
    }
    next_sphere += count;
    out.model.links[l] = {sphere_table + first, count, mode == 1 ? LinkMode::kSlippery : LinkMode::kSticky};
    CopyName(rec + image::link_offset::kName, image::kLinkNameBytes, out.link_names[l]);
  }
  if (next_sphere != s.sphere_count) return Fail(r, ImageFault::kBadLinks, image::offset::kSphereCount);
  return Status::kOk;
}

Status CheckSpheres(const std::uint8_t* img, const Sections& s, const Refusal& r) {
  for (std::uint32_t i = 0; i < s.sphere_count; ++i) {
    const std::size_t at = std::size_t{s.spheres.offset} + std::size_t{i} * image::kSphereRecordBytes;
    for (std::size_t c = 0; c < 3; ++c) {
      if (!WithinMagnitude(ReadI32(img + at + 4 * c), image::kMaxSphereCentreUm)) {
        return Fail(r, ImageFault::kSphereCentreOutOfRange, at + 4 * c);
      }
    }
    const std::int32_t radius = ReadI32(img + at + 12);
    if (radius <= 0 || radius > kMaxSphereRadiusUm) return Fail(r, ImageFault::kBadSphere, at + 12);
  }
  return Status::kOk;
}

// Optional: an image without kinematics describes spheres only (tools).
Status ReadKinematics(const std::uint8_t* img, const Sections& s, TablesView& out, const Refusal& r) {
  if (s.kinematics.size == 0) return Status::kOk;
  if (s.kinematics.size != image::kKinematicsBytes) {
    return Fail(r, ImageFault::kBadKinematics, image::offset::kKinematicsSize);
  }
  if (s.link_count != kExcavatorLinkCount) return Fail(r, ImageFault::kBadKinematics, image::offset::kLinkCount);
  const Status st = ParseKinematics(img + s.kinematics.offset, s.kinematics.offset, out.kinematics, r);
  if (st == Status::kOk) out.has_kinematics = true;
  return st;
}

Status ReadUtilities(const std::uint8_t* img, const Sections& s, TablesView& out, const Refusal& r) {
  std::uint32_t at = 0;
  const ImageFault why = ReadUtilitySection(img, s.utilities.offset, s.utility_count, at);
  if (why != ImageFault::kNone) return Fail(r, why, at);
  out.utility_records = s.utility_count != 0 ? img + s.utilities.offset : nullptr;
  return Status::kOk;
}

Status ParseInto(const std::uint8_t* img, std::size_t available, std::uint32_t expected_machine_id, TablesView& out,
                 const Refusal& r) {
  r.fault = ImageFault::kNone;
  r.at = 0;
  out = TablesView{};
  std::uint32_t size = 0;
  Sections sections{};
  if (const Status st = CheckFrame(img, available, expected_machine_id, size, r); st != Status::kOk) return st;
  ReadInfo(img, size, out.info);
  if (const Status st = ReadSections(img, size, sections, r); st != Status::kOk) return st;
  if (const Status st = ReadMap(img, sections.codes, out.info, out.map, r); st != Status::kOk) return st;
  if (const Status st = ReadBricks(img, sections.bricks, out.map, r); st != Status::kOk) return st;
  if (const Status st = ReadLinks(img, sections, out, r); st != Status::kOk) return st;
  if (const Status st = CheckSpheres(img, sections, r); st != Status::kOk) return st;
  if (const Status st = ReadKinematics(img, sections, out, r); st != Status::kOk) return st;
  return ReadUtilities(img, sections, out, r);
}

}  // namespace

CapsuleUm UtilityCapsuleAt(const TablesView& view, std::uint32_t i) {
  if (view.utility_records == nullptr || i >= view.info.utility_count) return {};
  return DecodeUtilityRecord(view.utility_records + std::size_t{i} * image::kUtilityRecordBytes);
}

Status ParseTablesImage(const std::uint8_t* img, std::size_t available, std::uint32_t expected_machine_id,
                        TablesView& out, ImageFault& fault, std::uint32_t& fault_at) {
  const Status status = ParseInto(img, available, expected_machine_id, out, Refusal{fault, fault_at});
  // A refused image leaves no half-filled view behind (links, map or
  // kinematics that were read before the fault): `out` is empty.
  if (status != Status::kOk) out = TablesView{};
  return status;
}

Status ParseTablesImage(const std::uint8_t* img, std::size_t available, std::uint32_t expected_machine_id,
                        TablesView& out, ImageFault& fault) {
  std::uint32_t fault_at = 0;
  return ParseTablesImage(img, available, expected_machine_id, out, fault, fault_at);
}

}  // namespace core
