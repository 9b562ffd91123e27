#include "core/link/operator_link.hpp"

namespace core::link {

void OperatorLink::Configure(const LinkConfig& config) {
  monitor_ = LinkMonitor(config);
  command_ = OperatorCommand{};
}

FrameEvent OperatorLink::Receive(const std::uint8_t* bytes, std::size_t size, std::uint64_t now_us) {
  const AcceptResult result = monitor_.Accept(bytes, size, now_us);
  if (result.event == FrameEvent::kGood) command_ = result.frame.command;
  return result.event;
}

LinkReport OperatorLink::Report(std::uint64_t now_us) const {
  return LinkReport{EvaluateLink(monitor_, now_us), LastGoodAgeUs(monitor_, now_us), monitor_.last_sequence(),
                    monitor_.counters()};
}

ReturnFrame MakeReturnFrame(const TelemetryRecord& record, std::uint32_t machine_id) {
  ReturnFrame f{};
  f.machine_id = machine_id;
  f.last_sequence = record.link.last_sequence;
  f.status = record.status;
  f.fault = record.fault;
  f.link_state = record.link.state;
  f.manipulator_clearance_um = record.manipulator_clearance_um;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) f.link_clearance_um[l] = record.link_clearance_um[l];
  f.counters = record.link.counters;
  f.last_good_age_us = record.link.last_good_age_us;
  return f;
}

}  // namespace core::link
