#include "tools/site/edt.hpp"

#include <algorithm>

#include "tools/site/parallel.hpp"

namespace tools::site::edt {

void Scratch::Resize(std::size_t n) {
  if (v.size() >= n + 1) return;
  v.resize(n + 1);
  z_num.resize(n + 2);
  z_den.resize(n + 2);
  in.resize(n);
  out.resize(n);
}

void LowerEnvelope(const std::uint32_t* f, std::size_t n, std::uint32_t cap, std::uint32_t* d, Scratch& s) {
  if (n == 0) return;
  s.Resize(n);
  std::int64_t* v = s.v.data();
  std::int64_t* zn = s.z_num.data();
  std::int64_t* zd = s.z_den.data();
  // Parabola p: y = (x - p)^2 + f[p]. Parabola q replaces the envelope's
  // last one from their intersection s = ((f[q] + q^2) - (f[p] + p^2)) /
  // (2q - 2p) onwards. z[0] = -inf (never popped), z[k+1] = +inf.
  std::size_t k = 0;
  v[0] = 0;
  for (std::size_t qi = 1; qi < n; ++qi) {
    const std::int64_t q = static_cast<std::int64_t>(qi);
    const std::int64_t fq = f[qi] + q * q;
    std::int64_t num = 0, den = 1;
    for (;;) {
      const std::int64_t p = v[k];
      num = fq - (static_cast<std::int64_t>(f[p]) + p * p);
      den = 2 * (q - p);
      // Pop while s <= z[k], compared exactly: num/den <= zn/zd with both
      // denominators positive. |num| < 2^34 (cap + 65535^2) and den < 2^18: no overflow.
      if (k > 0 && num * zd[k] <= zn[k] * den) {
        --k;
        continue;
      }
      break;
    }
    ++k;
    v[k] = q;
    zn[k] = num;
    zd[k] = den;
  }
  const std::size_t last = k;
  k = 0;
  for (std::size_t qi = 0; qi < n; ++qi) {
    const std::int64_t q = static_cast<std::int64_t>(qi);
    while (k < last && zn[k + 1] < q * zd[k + 1]) ++k;  // z[k+1] < q
    const std::int64_t dq = q - v[k];
    const std::int64_t value = dq * dq + f[v[k]];
    d[qi] = value < cap ? static_cast<std::uint32_t>(value) : cap;
  }
}

void SquaredEdt(const std::uint8_t* occ, std::size_t nx, std::size_t ny, std::size_t nz, std::uint32_t cap,
                std::uint32_t* out, unsigned threads) {
  threads = ThreadCount(threads);
  const std::size_t plane = nx * ny;
  // Pass x: distance along the row to the nearest occupied voxel.
  ParallelFor(nz, threads, [&](std::size_t k, unsigned) {
    for (std::size_t row = k * ny; row < (k + 1) * ny; ++row) {
      const std::uint8_t* o = occ + row * nx;
      std::uint32_t* d = out + row * nx;
      const std::int64_t far = static_cast<std::int64_t>(nx) + static_cast<std::int64_t>(cap) + 1;
      std::int64_t last = -far;
      for (std::size_t i = 0; i < nx; ++i) {
        if (o[i]) last = static_cast<std::int64_t>(i);
        const std::int64_t g = static_cast<std::int64_t>(i) - last;
        d[i] = g * g < cap ? static_cast<std::uint32_t>(g * g) : cap;
      }
      last = static_cast<std::int64_t>(nx) + far;
      for (std::size_t ii = nx; ii-- > 0;) {
        if (o[ii]) last = static_cast<std::int64_t>(ii);
        const std::int64_t g = last - static_cast<std::int64_t>(ii);
        if (g * g < d[ii]) d[ii] = static_cast<std::uint32_t>(g * g);
      }
    }
  });
  // Passes y and z work on slabs of whole x-rows: a slab is transposed into
  // a buffer (columns contiguous), transformed column by column, and
  // written back, so memory is read and written in rows. Columns whose
  // values are all cap stay cap.
  struct Buffers {
    std::vector<std::uint32_t> t, r;
    Scratch s;
  };
  std::vector<Buffers> buffers(threads);
  auto slab_pass = [&](std::size_t slabs, std::size_t n, std::size_t row_stride, std::size_t slab_stride) {
    ParallelFor(slabs, threads, [&](std::size_t slab, unsigned worker) {
      Buffers& b = buffers[worker];
      b.t.resize(nx * n);
      b.r.resize(nx * n);
      std::uint32_t* base = out + slab * slab_stride;
      for (std::size_t q = 0; q < n; ++q) {
        const std::uint32_t* row = base + q * row_stride;
        for (std::size_t i = 0; i < nx; ++i) b.t[i * n + q] = row[i];
      }
      for (std::size_t i = 0; i < nx; ++i) {
        const std::uint32_t* col = b.t.data() + i * n;
        std::uint32_t* res = b.r.data() + i * n;
        if (std::all_of(col, col + n, [cap](std::uint32_t v) { return v >= cap; })) {
          std::copy(col, col + n, res);
        } else {
          LowerEnvelope(col, n, cap, res, b.s);
        }
      }
      for (std::size_t q = 0; q < n; ++q) {
        std::uint32_t* row = base + q * row_stride;
        for (std::size_t i = 0; i < nx; ++i) row[i] = b.r[i * n + q];
      }
    });
  };
  slab_pass(nz, ny, nx, plane);  // y: one slab per k, rows j
  slab_pass(ny, nz, plane, nx);  // z: one slab per j, rows k
}

}  // namespace tools::site::edt
