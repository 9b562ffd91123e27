#include "tools/common/incursion_line.hpp"

#include <map>
#include <sstream>

#include "tools/common/tool_error.hpp"

namespace tools {
namespace {

bool Unsigned(const std::string& t, std::uint64_t max, std::uint64_t& out) {
  if (t.empty() || t.size() > 20) return false;
  std::uint64_t v = 0;
  for (const char c : t) {
    if (c < '0' || c > '9') return false;
    const auto d = static_cast<std::uint64_t>(c - '0');
    if (d > max || v > (max - d) / 10) return false;
    v = v * 10 + d;
  }
  out = v;
  return true;
}

bool Name(const std::string& t) {
  if (t.empty() || t.size() > 40) return false;
  for (const char c : t) {
    if (!((c >= 'a' && c <= 'z') || c == '_')) return false;
  }
  return true;
}

}  // namespace

std::string ParseIncursionLine(const std::string& line, IncursionRecord& out) {
  std::string text = line;
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ')) text.pop_back();
  if (text.rfind("INC ", 0) != 0) return "expected a line starting \"INC \"";
  std::istringstream in(text.substr(4));
  std::map<std::string, std::string> fields;
  std::string token;
  while (in >> token) {
    const std::size_t eq = token.find('=');
    if (eq == std::string::npos || eq == 0) return "expected key=value, found \"" + token + "\"";
    if (!fields.emplace(token.substr(0, eq), token.substr(eq + 1)).second) {
      return "field \"" + token.substr(0, eq) + "\" given twice";
    }
  }
  static const char* const kKeys[] = {"seq",    "link", "zone",    "cycle", "t_us", "dur_us", "cycles",
                                      "min_um", "at",   "outcome", "seen",  "open", "lost"};
  if (fields.size() != std::size(kKeys))
    return "expected the 13 fields seq .. lost, found " + std::to_string(fields.size());
  for (const char* key : kKeys) {
    if (fields.count(key) == 0) return std::string("missing field \"") + key + "\"";
  }
  IncursionRecord r;
  std::uint64_t v = 0;
  const auto number = [&](const char* key, std::uint64_t max, std::uint64_t& to) {
    return Unsigned(fields[key], max, to) ? std::string()
                                          : std::string(key) + ": expected an integer 0 .. " + std::to_string(max) +
                                                ", found \"" + fields[key] + "\"";
  };
  std::string e;
  if (!(e = number("seq", UINT32_MAX, r.sequence)).empty()) return e;
  if (!(e = number("link", 7, v)).empty()) return e;
  r.link = static_cast<std::uint32_t>(v);
  r.zone = fields["zone"];
  if (r.zone != "warning" && r.zone != "stop") return "zone: expected warning or stop, found \"" + r.zone + "\"";
  if (!(e = number("cycle", UINT32_MAX, r.start_cycle)).empty()) return e;
  if (!(e = number("t_us", UINT64_MAX, r.start_time_us)).empty()) return e;
  if (!(e = number("dur_us", UINT64_MAX, r.duration_us)).empty()) return e;
  if (!(e = number("cycles", UINT32_MAX, r.cycles)).empty()) return e;
  const std::string& min = fields["min_um"];
  const bool negative = !min.empty() && min[0] == '-';
  if (!Unsigned(negative ? min.substr(1) : min, negative ? 2147483648u : 2147483647u, v)) {
    return "min_um: expected an integer -2147483648 .. 2147483647, found \"" + min + "\"";
  }
  r.min_clearance_um = negative ? -static_cast<std::int64_t>(v) : static_cast<std::int64_t>(v);
  if (!(e = number("at", UINT32_MAX, r.min_cycle)).empty()) return e;
  r.min_outcome = fields["outcome"];
  if (!Name(r.min_outcome)) return "outcome: expected a name of 1 to 40 letters, found \"" + r.min_outcome + "\"";
  if (!(e = number("seen", 65535, v)).empty()) return e;
  r.outcomes = static_cast<std::uint32_t>(v);
  if (!(e = number("open", 1, v)).empty()) return e;
  r.open = v == 1;
  if (!(e = number("lost", UINT32_MAX, r.lost)).empty()) return e;
  out = r;
  return "";
}

std::vector<IncursionRecord> ParseIncursionLines(const std::vector<std::string>& lines, const std::string& name) {
  std::vector<IncursionRecord> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("INC ", 0) != 0) continue;
    IncursionRecord r;
    const std::string error = ParseIncursionLine(lines[i], r);
    if (!error.empty()) throw ToolError(name, "line " + std::to_string(i + 1), error);
    out.push_back(r);
  }
  return out;
}

}  // namespace tools
