// Canonical status codes and Result<T> for the core, HAL and firmware, in the
// style of Pigweed's pw_status: no exceptions, every failure is a value.
#pragma once

#include <cstdint>

namespace core {

enum class Status : std::uint8_t {
  kOk = 0,
  kInvalidArgument,     // a parameter is outside its documented domain
  kOutOfRange,          // a value or index lies outside a table or a limit
  kDataLoss,            // a table image failed its integrity check (CRC, size)
  kFailedPrecondition,  // the call is not valid in the current state
  kResourceExhausted,   // a compile-time capacity would be exceeded
  kUnimplemented,       // a format version or feature this build does not know
  kPermissionDenied,    // a table image built for another machine
  kUnavailable,         // nothing to read now (no frame waiting); try again later
};

// Short stable names, for telemetry and error messages.
constexpr const char* StatusName(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kInvalidArgument: return "invalid_argument";
    case Status::kOutOfRange: return "out_of_range";
    case Status::kDataLoss: return "data_loss";
    case Status::kFailedPrecondition: return "failed_precondition";
    case Status::kResourceExhausted: return "resource_exhausted";
    case Status::kUnimplemented: return "unimplemented";
    case Status::kPermissionDenied: return "permission_denied";
    case Status::kUnavailable: return "unavailable";
  }
  return "unknown";
}

// A value or the reason there is none. T must be default-constructible and
// trivially copyable; the core never needs more.
template <typename T>
class [[nodiscard]] Result {
 public:
  constexpr Result(T value) : value_(value), status_(Status::kOk) {}  // NOLINT: implicit by design
  constexpr Result(Status status) : value_{}, status_(status) {}      // NOLINT: implicit by design

  constexpr bool ok() const { return status_ == Status::kOk; }
  constexpr Status status() const { return status_; }
  // Only meaningful when ok(); otherwise a default-constructed T.
  constexpr const T& value() const { return value_; }

 private:
  T value_;
  Status status_;
};

}  // namespace core
