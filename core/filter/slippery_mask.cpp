#include "core/filter/slippery_mask.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {
namespace {

constexpr int Sign(std::int32_t v) { return static_cast<int>(v > 0) - static_cast<int>(v < 0); }

// Two surviving components whose combination collides: the smaller one
// gives way; on a tie the first is kept.
constexpr void KeepLarger(bool& a, bool& b, std::uint32_t abs_a, std::uint32_t abs_b) {
  if (abs_a >= abs_b) {
    b = false;
  } else {
    a = false;
  }
}

}  // namespace

SlipperyCommand PrepareSlippery(const Vec3Um& d) {
  return {Sign(d.x), Sign(d.y), Sign(d.z), fx::AbsU32(d.x), fx::AbsU32(d.y), fx::AbsU32(d.z)};
}

LambdaMask SlipperyMask(const VoxelMapView& map, const VoxelIndex& v_a, const Vec3Um& d, WorkCounter& work) {
  return SlipperyMask(map, v_a, PrepareSlippery(d), work);
}

LambdaMask SlipperyMask(const VoxelMapView& map, const VoxelIndex& v_a, const SlipperyCommand& d, WorkCounter& work) {
  const int sx = d.sx, sy = d.sy, sz = d.sz;
  const std::uint32_t ax = d.ax, ay = d.ay, az = d.az;

  const VoxelMapView::Neighbourhood around(map, v_a);
  // The reads in a local, added once: nothing reads the counter meanwhile.
  std::uint32_t reads = 1;
  const std::uint8_t here = around.At(0, 0, 0);
  auto lower = [&](int i, int j, int k) {
    ++reads;
    return around.At(i, j, k) < here;
  };

  // A zero component is "not commanded": λ stays 1 and it adds nothing.
  LambdaMask m;
  // Faces: one component at a time.
  if (sx != 0 && lower(sx, 0, 0)) m.x = false;
  if (sy != 0 && lower(0, sy, 0)) m.y = false;
  if (sz != 0 && lower(0, 0, sz)) m.z = false;
  const bool cx = sx != 0 && m.x;
  const bool cy = sy != 0 && m.y;
  const bool cz = sz != 0 && m.z;
  // Edges: two surviving components whose combination collides.
  bool ex = cx, ey = cy, ez = cz;  // still commanded and surviving
  if (ex && ey && lower(sx, sy, 0)) KeepLarger(ex, ey, ax, ay);
  if (ex && ez && lower(sx, 0, sz)) KeepLarger(ex, ez, ax, az);
  if (ey && ez && lower(0, sy, sz)) KeepLarger(ey, ez, ay, az);
  // The three-component corner.
  if (ex && ey && ez && lower(sx, sy, sz)) {
    if (ax >= ay && ax >= az) {
      ey = false;
      ez = false;
    } else if (ay >= az) {
      ex = false;
      ez = false;
    } else {
      ex = false;
      ey = false;
    }
  }
  if (cx && !ex) m.x = false;
  if (cy && !ey) m.y = false;
  if (cz && !ez) m.z = false;
  work.voxel_reads += reads;
  return m;
}

}  // namespace core
