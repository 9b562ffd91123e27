// The few C library routines the compiler itself may call (struct copies,
// zeroing), for a firmware linked without any libc: bounded loops, a word
// at a time where both ends allow it (the cycle zeroes and copies a few KiB
// of records per period). Compiled with -fno-tree-loop-distribute-patterns,
// so these loops are not turned back into calls to themselves.
#include <cstddef>
#include <cstdint>

namespace {

// A word that may alias any object, as a C library's own word loops do.
using Word = std::uint32_t __attribute__((may_alias));

bool Aligned(const void* p) { return (reinterpret_cast<std::uintptr_t>(p) & 3u) == 0; }

}  // namespace

extern "C" {

void* memcpy(void* dst, const void* src, std::size_t n) {
  auto* d = static_cast<std::uint8_t*>(dst);
  const auto* s = static_cast<const std::uint8_t*>(src);
  std::size_t i = 0;
  if (((reinterpret_cast<std::uintptr_t>(d) ^ reinterpret_cast<std::uintptr_t>(s)) & 3u) == 0) {
    for (; i < n && !Aligned(d + i); ++i) d[i] = s[i];
    for (; i + 4 <= n; i += 4) *reinterpret_cast<Word*>(d + i) = *reinterpret_cast<const Word*>(s + i);
  }
  for (; i < n; ++i) d[i] = s[i];
  return dst;
}

void* memmove(void* dst, const void* src, std::size_t n) {
  auto* d = static_cast<std::uint8_t*>(dst);
  const auto* s = static_cast<const std::uint8_t*>(src);
  if (d < s) {
    for (std::size_t i = 0; i < n; ++i) d[i] = s[i];
  } else {
    for (std::size_t i = n; i > 0; --i) d[i - 1] = s[i - 1];
  }
  return dst;
}

void* memset(void* dst, int value, std::size_t n) {
  auto* d = static_cast<std::uint8_t*>(dst);
  const auto byte = static_cast<std::uint8_t>(value);
  std::size_t i = 0;
  for (; i < n && !Aligned(d + i); ++i) d[i] = byte;
  const std::uint32_t word = 0x01010101u * byte;
  for (; i + 4 <= n; i += 4) *reinterpret_cast<Word*>(d + i) = word;
  for (; i < n; ++i) d[i] = byte;
  return dst;
}

int memcmp(const void* a, const void* b, std::size_t n) {
  const auto* x = static_cast<const std::uint8_t*>(a);
  const auto* y = static_cast<const std::uint8_t*>(b);
  for (std::size_t i = 0; i < n; ++i) {
    if (x[i] != y[i]) return x[i] < y[i] ? -1 : 1;
  }
  return 0;
}

}  // extern "C"
