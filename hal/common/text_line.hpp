// A fixed-capacity text line for log and console messages: no printf, no
// heap. Shared by the firmware loop and the board backends; silently
// truncates at its capacity.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace hal {

class TextLine {
 public:
  TextLine& Text(const char* s) {
    for (std::size_t i = 0; s != nullptr && s[i] != '\0' && used_ + 1 < kCapacity; ++i) buffer_[used_++] = s[i];
    buffer_[used_] = '\0';
    return *this;
  }
  // Any integer type: one template, since the fixed-width types are
  // different fundamental types on the host and on arm-none-eabi.
  template <typename T>
  requires std::is_integral_v<T> TextLine& Dec(T v) {
    if constexpr (std::is_signed_v<T>) {
      const auto wide = static_cast<std::int64_t>(v);
      // Magnitude without overflowing at INT64_MIN.
      const bool negative = wide < 0;
      const std::uint64_t magnitude =
          negative ? static_cast<std::uint64_t>(-(wide + 1)) + 1 : static_cast<std::uint64_t>(wide);
      return Digits(magnitude, negative);
    } else {
      return Digits(static_cast<std::uint64_t>(v), false);
    }
  }
  TextLine& Hex32(std::uint32_t v) {
    constexpr char kDigits[] = "0123456789abcdef";
    Text("0x");
    for (int shift = 28; shift >= 0 && used_ + 1 < kCapacity; shift -= 4) buffer_[used_++] = kDigits[(v >> shift) & 15];
    buffer_[used_] = '\0';
    return *this;
  }
  const char* c_str() const { return buffer_; }

 private:
  TextLine& Digits(std::uint64_t v, bool negative) {
    char digits[20];
    std::size_t n = 0;
    do {
      digits[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0 && n < sizeof(digits));
    if (negative) Text("-");
    while (n > 0 && used_ + 1 < kCapacity) buffer_[used_++] = digits[--n];
    buffer_[used_] = '\0';
    return *this;
  }

  static constexpr std::size_t kCapacity = 200;
  char buffer_[kCapacity] = {};
  std::size_t used_ = 0;
};

}  // namespace hal
