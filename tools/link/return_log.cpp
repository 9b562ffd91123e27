#include "tools/link/return_log.hpp"

#include <nlohmann/json.hpp>

#include "tools/link/endpoint.hpp"

namespace tools::link {
namespace {

using core::link::FrameVerdict;

nlohmann::json CountersJson(const core::link::LinkCounters& c) {
  return {{"good", c.good},   {"corruption", c.corruption},   {"repetition", c.repetition},
          {"loss", c.loss},   {"wrong_order", c.wrong_order}, {"insertion", c.insertion},
          {"delay", c.delay}, {"masquerade", c.masquerade},   {"addressing", c.addressing}};
}

}  // namespace

std::string HexBytes(const std::uint8_t* bytes, std::size_t size) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  s.reserve(2 * size);
  for (std::size_t i = 0; i < size; ++i) {
    s += kDigits[bytes[i] >> 4];
    s += kDigits[bytes[i] & 0x0F];
  }
  return s;
}

std::string ReturnFrameJsonLine(std::uint64_t receive_time_us, const std::uint8_t* bytes, std::size_t size,
                                FrameVerdict verdict, const core::link::ReturnFrame& f) {
  nlohmann::ordered_json j;
  j["receive_time_us"] = receive_time_us;
  j["verdict"] = core::link::FrameVerdictName(verdict);
  j["size"] = size;
  if (verdict == FrameVerdict::kOk) {
    j["status"] = static_cast<unsigned>(f.status);
    j["status_name"] = core::CycleStatusName(f.status);
    j["fault"] = static_cast<unsigned>(f.fault);
    j["fault_name"] = core::FaultCodeName(f.fault);
    j["link_state"] = static_cast<unsigned>(f.link_state);
    j["link_state_name"] = core::link::LinkStateName(f.link_state);
    j["machine_id"] = FormatLinkId(f.machine_id);
    j["last_sequence"] = f.last_sequence;
    j["manipulator_clearance_um"] = f.manipulator_clearance_um;
    j["link_clearance_um"] = f.link_clearance_um;
    j["counters"] = CountersJson(f.counters);
    j["last_good_age_us"] = f.last_good_age_us;
  }
  const std::size_t logged = size < kMaxLoggedRawBytes ? size : kMaxLoggedRawBytes;
  j["raw"] = HexBytes(bytes, logged);
  if (logged < size) j["raw_truncated"] = true;
  return j.dump();
}

FrameVerdict ReturnTotals::Take(const std::uint8_t* bytes, std::size_t size, core::link::ReturnFrame& frame) {
  const FrameVerdict verdict = core::link::DecodeReturnFrame(bytes, size, frame);
  if (verdict == FrameVerdict::kOk) {
    ++good_returns;
    last = frame;
  } else {
    ++bad_returns;
  }
  return verdict;
}

std::string ReturnTotals::SummaryLine() const {
  std::string s = "frames_sent=" + std::to_string(frames_sent) +
                  " return_frames_received=" + std::to_string(good_returns + bad_returns) +
                  " bad_return_frames=" + std::to_string(bad_returns);
  if (!last) return s + " last_status=n/a last_fault=n/a last_link_state=n/a";
  return s + " last_status=" + core::CycleStatusName(last->status) + " last_fault=" + core::FaultCodeName(last->fault) +
         " last_link_state=" + core::link::LinkStateName(last->link_state);
}

}  // namespace tools::link
