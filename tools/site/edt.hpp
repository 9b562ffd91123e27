// Exact Euclidean distance transform of a voxel occupancy grid (method §2):
// separable, linear time, no chamfer approximation. Each pass computes the
// lower envelope of parabolas of Felzenszwalb & Huttenlocher ("Distance
// Transforms of Sampled Functions", 2012), with the envelope breakpoints
// kept as exact rationals in 64-bit integers, so the result is exactly the
// squared distance between voxel centres (in voxel units), not a rounding
// of it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tools::site::edt {

// Working arrays of one 1-D pass, reused across rows.
struct Scratch {
  std::vector<std::int64_t> v;      // parabola apexes
  std::vector<std::int64_t> z_num;  // breakpoints z[k] = z_num / z_den
  std::vector<std::int64_t> z_den;
  std::vector<std::uint32_t> in, out;
  void Resize(std::size_t n);
};

// d[q] = min(cap, min over p of (q - p)^2 + f[p]) for q in [0, n).
void LowerEnvelope(const std::uint32_t* f, std::size_t n, std::uint32_t cap, std::uint32_t* d, Scratch& s);

// out[v] = min(cap, squared distance in voxel units from voxel v to the
// nearest occupied voxel); cap where there is none. x fastest.
void SquaredEdt(const std::uint8_t* occupied, std::size_t nx, std::size_t ny, std::size_t nz, std::uint32_t cap,
                std::uint32_t* out, unsigned threads);

}  // namespace tools::site::edt
