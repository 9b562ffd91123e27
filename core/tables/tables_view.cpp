#include "core/tables/tables_view.hpp"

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

Status Fail(ImageFault& fault, ImageFault why) {
  fault = why;
  return ImageFaultStatus(why);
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
  }
  return "unknown";
}

Status ImageFaultStatus(ImageFault fault) {
  switch (fault) {
    case ImageFault::kNone: return Status::kOk;
    case ImageFault::kTruncated:
    case ImageFault::kBadCrc: return Status::kDataLoss;
    case ImageFault::kBadVersion: return Status::kUnimplemented;
    case ImageFault::kWrongMachine: return Status::kPermissionDenied;
    case ImageFault::kCapacity: return Status::kResourceExhausted;
    case ImageFault::kMisaligned:
    case ImageFault::kBadMagic:
    case ImageFault::kBadHeaderSize:
    case ImageFault::kBadSection:
    case ImageFault::kBadMapGeometry:
    case ImageFault::kBadLinks:
    case ImageFault::kBadSphere:
    case ImageFault::kBadKinematics: return Status::kInvalidArgument;
  }
  return Status::kInvalidArgument;
}

namespace {

Status ParseInto(const std::uint8_t* img, std::size_t available, std::uint32_t expected_machine_id, TablesView& out,
                 ImageFault& fault) {
  fault = ImageFault::kNone;
  out = TablesView{};
  if (img == nullptr || available < image::kHeaderBytes) return Fail(fault, ImageFault::kTruncated);
  if (ReadU32(img + image::offset::kMagic) != image::kMagic) return Fail(fault, ImageFault::kBadMagic);
  if (ReadU16(img + image::offset::kVersion) != image::kFormatVersion) return Fail(fault, ImageFault::kBadVersion);
  if (ReadU16(img + image::offset::kHeaderSize) != image::kHeaderBytes) {
    return Fail(fault, ImageFault::kBadHeaderSize);
  }
  const std::uint32_t size = ReadU32(img + image::offset::kImageSize);
  if (size < image::kHeaderBytes || size > available) return Fail(fault, ImageFault::kTruncated);
  const std::uint32_t crc = ReadU32(img + image::offset::kCrc);
  if (image::ComputeImageCrc(img, size) != crc) return Fail(fault, ImageFault::kBadCrc);
  const std::uint32_t machine_id = ReadU32(img + image::offset::kMachineId);
  if (expected_machine_id != kAnyMachine && machine_id != expected_machine_id) {
    return Fail(fault, ImageFault::kWrongMachine);
  }
  if (reinterpret_cast<std::uintptr_t>(img) % 4 != 0) return Fail(fault, ImageFault::kMisaligned);

  TablesInfo& info = out.info;
  info.format_version = image::kFormatVersion;
  info.image_bytes = size;
  info.crc32 = crc;
  info.machine_id = machine_id;
  CopyName(img + image::offset::kMachineName, image::kMachineNameBytes, info.machine_name);
  info.site_id = ReadU32(img + image::offset::kSiteId);
  info.suggested_k_um = ReadI32(img + image::offset::kSuggestedKUm);
  info.map_slack_um = ReadI32(img + image::offset::kMapSlackUm);
  info.sphere_beta_um = ReadI32(img + image::offset::kSphereBetaUm);

  const Section codes{ReadU32(img + image::offset::kCodesOffset), ReadU32(img + image::offset::kCodesSize)};
  const std::uint32_t link_count = ReadU32(img + image::offset::kLinkCount);
  const std::uint32_t sphere_count = ReadU32(img + image::offset::kSphereCount);
  if (link_count > kMaxLinks || sphere_count > kMaxSpheres) return Fail(fault, ImageFault::kCapacity);
  const Section links{ReadU32(img + image::offset::kLinksOffset), link_count * image::kLinkRecordBytes};
  const Section spheres{ReadU32(img + image::offset::kSpheresOffset), sphere_count * image::kSphereRecordBytes};
  const Section kin{ReadU32(img + image::offset::kKinematicsOffset), ReadU32(img + image::offset::kKinematicsSize)};
  const Section all[4] = {codes, links, spheres, kin};
  for (int a = 0; a < 4; ++a) {
    if (all[a].size != 0 && !SectionFits(all[a], size)) return Fail(fault, ImageFault::kBadSection);
    for (int b = a + 1; b < 4; ++b) {
      if (Overlap(all[a], all[b])) return Fail(fault, ImageFault::kBadSection);
    }
  }

  VoxelGridGeometry g{};
  g.nx = ReadU16(img + image::offset::kNx);
  g.ny = ReadU16(img + image::offset::kNy);
  g.nz = ReadU16(img + image::offset::kNz);
  g.origin_um = {ReadI32(img + image::offset::kOriginX), ReadI32(img + image::offset::kOriginY),
                 ReadI32(img + image::offset::kOriginZ)};
  g.voxel_um = ReadI32(img + image::offset::kVoxelUm);
  g.code_step_um = ReadI32(img + image::offset::kCodeStepUm);
  if (codes.size == 0) return Fail(fault, ImageFault::kBadMapGeometry);
  const Result<VoxelMapView> map = VoxelMapView::Create(g, img + codes.offset, codes.size);
  if (!map.ok()) return Fail(fault, ImageFault::kBadMapGeometry);
  out.map = map.value();

  // Sphere records are four LE int32, exactly SphereUm's layout on the
  // little-endian targets we build for, so the model points into the image.
  static_assert(sizeof(SphereUm) == image::kSphereRecordBytes, "sphere record layout");
  const auto* sphere_table = reinterpret_cast<const SphereUm*>(img + spheres.offset);
  std::uint32_t next_sphere = 0;
  out.model.link_count = link_count;
  for (std::uint32_t l = 0; l < link_count; ++l) {
    const std::uint8_t* rec = img + links.offset + l * image::kLinkRecordBytes;
    const std::uint32_t first = ReadU32(rec + image::link_offset::kFirstSphere);
    const std::uint32_t count = ReadU32(rec + image::link_offset::kSphereCount);
    const std::uint8_t mode = rec[image::link_offset::kMode];
    // Links must tile the sphere table in order, so each sphere has one owner.
    if (first != next_sphere || count > sphere_count - next_sphere || mode > 1) {
      return Fail(fault, ImageFault::kBadLinks);
    }
    next_sphere += count;
    out.model.links[l] = {sphere_table + first, count, mode == 1 ? LinkMode::kSlippery : LinkMode::kSticky};
    CopyName(rec + image::link_offset::kName, image::kLinkNameBytes, out.link_names[l]);
  }
  if (next_sphere != sphere_count) return Fail(fault, ImageFault::kBadLinks);
  for (std::uint32_t s = 0; s < sphere_count; ++s) {
    const std::int32_t r = ReadI32(img + spheres.offset + s * image::kSphereRecordBytes + 12);
    if (r <= 0 || r > kMaxSphereRadiusUm) return Fail(fault, ImageFault::kBadSphere);
  }

  if (kin.size != 0) {
    if (kin.size != image::kKinematicsBytes) return Fail(fault, ImageFault::kBadKinematics);
    const std::uint8_t* k = img + kin.offset;
    ExcavatorParams& p = out.kinematics;
    std::int32_t f[image::kKinematicsBytes / 4];
    for (std::uint32_t i = 0; i < image::kKinematicsBytes / 4; ++i) f[i] = ReadI32(k + 4 * i);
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
      if (p.joint_min[j].raw > p.joint_max[j].raw || p.joint_rate_max_per_s[j].raw <= 0) {
        return Fail(fault, ImageFault::kBadKinematics);
      }
    }
    if (p.boom_length_um <= 0 || p.stick_length_um <= 0 || p.bucket_length_um <= 0 || link_count != kExcavatorLinkCount) {
      return Fail(fault, ImageFault::kBadKinematics);
    }
    out.has_kinematics = true;
  }
  return Status::kOk;
}

}  // namespace

Status ParseTablesImage(const std::uint8_t* img, std::size_t available, std::uint32_t expected_machine_id,
                        TablesView& out, ImageFault& fault) {
  const Status status = ParseInto(img, available, expected_machine_id, out, fault);
  // A refused image leaves no half-filled view behind (links, map or
  // kinematics that were read before the fault): `out` is empty.
  if (status != Status::kOk) out = TablesView{};
  return status;
}

}  // namespace core
