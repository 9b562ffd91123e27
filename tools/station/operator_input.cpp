#include "tools/station/operator_input.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace tools::station {

std::string ParsePageMessage(const std::string& text, OperatorInput& input, bool& stop) {
  stop = false;
  // An input message is a few dozen bytes: anything far longer is refused before it is parsed.
  if (text.size() > kMaxPageMessageBytes) {
    return "a message of " + std::to_string(text.size()) + " bytes (at most " + std::to_string(kMaxPageMessageBytes) +
           " expected)";
  }
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return "expected a JSON object";
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string()) return "expected \"type\": \"input\" or \"stop\"";
  if (*type == "stop") {
    stop = true;
    return "stop";
  }
  if (*type != "input") return "unknown message type " + type->dump() + " (expected \"input\" or \"stop\")";
  OperatorInput parsed;
  for (const auto& [key, flag] : {std::pair{"deadman", &parsed.deadman}, std::pair{"ack", &parsed.acknowledge}}) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_boolean()) return std::string("expected \"") + key + "\": true or false";
    *flag = it->get<bool>();
  }
  const auto axes = j.find("axes");
  if (axes == j.end() || !axes->is_array() || axes->size() != 4) {
    return "expected \"axes\": [reach, swing, lift, curl], four numbers in [-1, 1]";
  }
  for (std::size_t i = 0; i < 4; ++i) {
    const nlohmann::json& a = (*axes)[i];
    if (!a.is_number()) return "axes[" + std::to_string(i) + "]: expected a number in [-1, 1]";
    const double v = a.get<double>();
    if (!std::isfinite(v) || v < -1.0 || v > 1.0)
      return "axes[" + std::to_string(i) + "]: expected [-1, 1], found " + a.dump();
    parsed.axes[i] = v;
  }
  input = parsed;
  return "";
}

core::OperatorCommand CommandOf(const OperatorInput& input) {
  core::OperatorCommand c{};
  if (input.deadman && !input.acknowledge) {
    std::int16_t* axes[4] = {&c.reach, &c.swing, &c.lift, &c.curl};
    for (std::size_t i = 0; i < 4; ++i) {
      *axes[i] = static_cast<std::int16_t>(std::lround(input.axes[i] * core::link::kAxisLimitPerMille));
    }
  }
  c.acknowledge = input.acknowledge;
  return c;
}

void CommandSource::OnInput(const OperatorInput& input, std::uint64_t now_us, std::uint64_t client) {
  input_ = input;
  input_us_ = now_us;
  has_input_ = true;
  driver_ = client;
}

void CommandSource::Stop(std::uint64_t client) {
  if (client != driver_) return;
  has_input_ = false;
  input_ = {};
}

bool CommandSource::NextFrame(std::uint64_t now_us, std::uint8_t (&out)[core::link::kCommandFrameBytes]) {
  sending_ = has_input_ && now_us >= input_us_ && now_us - input_us_ <= kInputFreshUs;
  if (!sending_) return false;
  const core::link::CommandFrame frame{CommandOf(input_), ++sequence_, source_id_, destination_id_, now_us};
  core::link::EncodeCommandFrame(frame, out);
  ++frames_;
  return true;
}

}  // namespace tools::station
