// Tiny, allocation-free text building for log lines (no printf on target).
#pragma once

#include <cstddef>
#include <cstdint>

namespace firmware {

class Line {
 public:
  Line& Text(const char* s) {
    for (std::size_t i = 0; s[i] != '\0' && used_ + 1 < kCapacity; ++i) buffer_[used_++] = s[i];
    buffer_[used_] = '\0';
    return *this;
  }
  Line& Dec(std::int64_t v) {
    char digits[24];
    std::size_t n = 0;
    const bool negative = v < 0;
    std::uint64_t u = negative ? static_cast<std::uint64_t>(-(v + 1)) + 1 : static_cast<std::uint64_t>(v);
    do {
      digits[n++] = static_cast<char>('0' + u % 10);
      u /= 10;
    } while (u != 0 && n < sizeof(digits));
    if (negative) Text("-");
    while (n > 0 && used_ + 1 < kCapacity) buffer_[used_++] = digits[--n];
    buffer_[used_] = '\0';
    return *this;
  }
  Line& Hex32(std::uint32_t v) {
    constexpr char kDigits[] = "0123456789abcdef";
    Text("0x");
    for (int shift = 28; shift >= 0 && used_ + 1 < kCapacity; shift -= 4) buffer_[used_++] = kDigits[(v >> shift) & 15];
    buffer_[used_] = '\0';
    return *this;
  }
  const char* c_str() const { return buffer_; }

 private:
  static constexpr std::size_t kCapacity = 160;
  char buffer_[kCapacity] = {};
  std::size_t used_ = 0;
};

}  // namespace firmware
