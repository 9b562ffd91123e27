// A fixed-capacity text line for the board's console messages (no printf,
// no heap). Silently truncates at its capacity.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hal::mps2 {

class LineBuffer {
 public:
  LineBuffer& Text(const char* s) {
    for (std::size_t i = 0; s != nullptr && s[i] != '\0' && used_ + 1 < kCapacity; ++i) buffer_[used_++] = s[i];
    buffer_[used_] = '\0';
    return *this;
  }
  LineBuffer& Dec(std::uint64_t v) {
    char digits[20];
    std::size_t n = 0;
    do {
      digits[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0 && n < sizeof(digits));
    while (n > 0 && used_ + 1 < kCapacity) buffer_[used_++] = digits[--n];
    buffer_[used_] = '\0';
    return *this;
  }
  LineBuffer& Hex(std::uint32_t v) {
    constexpr char kDigits[] = "0123456789abcdef";
    Text("0x");
    for (int shift = 28; shift >= 0 && used_ + 1 < kCapacity; shift -= 4) buffer_[used_++] = kDigits[(v >> shift) & 15];
    buffer_[used_] = '\0';
    return *this;
  }
  const char* c_str() const { return buffer_; }

 private:
  static constexpr std::size_t kCapacity = 200;
  char buffer_[kCapacity] = {};
  std::size_t used_ = 0;
};

}  // namespace hal::mps2
