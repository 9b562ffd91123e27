#include "tools/common/json_reader.hpp"

#include <cmath>
#include <sstream>

#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace tools {
namespace {

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string DescribeJson(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::boolean: return std::string("boolean ") + (v.get<bool>() ? "true" : "false");
    case nlohmann::json::value_t::string: {
      std::string s = v.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 40) + "...";
      return "string \"" + s + "\"";
    }
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float: return "number " + FormatNumber(v.get<double>());
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::array: return "an array of " + std::to_string(v.size());
    default: return "an unsupported value";
  }
}

nlohmann::json JsonReader::ParseText(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Turn the byte offset into line:column, which is what an editor shows.
    std::size_t line = 1, column = 1;
    const std::size_t end = e.byte == 0 ? 0 : std::min<std::size_t>(e.byte - 1, text.size());
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    throw ToolError(file, "line " + std::to_string(line) + ", column " + std::to_string(column),
                    "invalid JSON: " + what);
  }
}

nlohmann::json JsonReader::ParseFile(const std::string& path) { return ParseText(ReadTextFile(path), path); }

JsonReader::JsonReader(const nlohmann::json& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {}

std::string JsonReader::KeyPath(const char* key) const {
  return path_.empty() ? std::string(key) : path_ + "." + key;
}

void JsonReader::Fail(const std::string& message) const {
  throw ToolError(file_, path_.empty() ? std::string("top level") : path_, message);
}

void JsonReader::Fail(const char* key, const std::string& message) const {
  throw ToolError(file_, KeyPath(key), message);
}

void JsonReader::RequireKeys(std::initializer_list<const char*> allowed) const {
  if (!node_.is_object()) Fail("expected an object, found " + DescribeJson(node_));
  for (const auto& item : node_.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || item.key() == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      throw ToolError(file_, KeyPath(item.key().c_str()), "unknown key; expected one of: " + list);
    }
  }
}

bool JsonReader::Has(const char* key) const { return node_.is_object() && node_.contains(key); }

const nlohmann::json& JsonReader::Get(const char* key) const {
  if (!node_.is_object()) Fail("expected an object, found " + DescribeJson(node_));
  const auto it = node_.find(key);
  if (it == node_.end()) Fail(key, "missing required key");
  return *it;
}

double JsonReader::CheckNumber(const nlohmann::json& v, const std::string& where, double min, double max) const {
  if (!v.is_number()) {
    throw ToolError(file_, where, "expected a number in [" + FormatNumber(min) + ", " + FormatNumber(max) +
                                      "], found " + DescribeJson(v));
  }
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < min || d > max) {
    throw ToolError(file_, where, "out of range: expected a number in [" + FormatNumber(min) + ", " +
                                      FormatNumber(max) + "], found " + FormatNumber(d));
  }
  return d;
}

double JsonReader::Number(const char* key, double min, double max) const {
  return CheckNumber(Get(key), KeyPath(key), min, max);
}

double JsonReader::NumberOr(const char* key, double fallback, double min, double max) const {
  return Has(key) ? Number(key, min, max) : fallback;
}

std::int64_t JsonReader::Integer(const char* key, std::int64_t min, std::int64_t max) const {
  const nlohmann::json& v = Get(key);
  if (!v.is_number_integer()) {
    Fail(key, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], found " +
                  DescribeJson(v));
  }
  const std::int64_t i = v.get<std::int64_t>();
  if (i < min || i > max) {
    Fail(key, "out of range: expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                  "], found " + std::to_string(i));
  }
  return i;
}

std::int64_t JsonReader::IntegerOr(const char* key, std::int64_t fallback, std::int64_t min, std::int64_t max) const {
  return Has(key) ? Integer(key, min, max) : fallback;
}

std::string JsonReader::String(const char* key) const {
  const nlohmann::json& v = Get(key);
  if (!v.is_string()) Fail(key, "expected a string, found " + DescribeJson(v));
  return v.get<std::string>();
}

std::string JsonReader::StringOr(const char* key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

std::string JsonReader::Choice(const char* key, std::initializer_list<const char*> choices) const {
  const std::string s = String(key);
  std::string list;
  for (const char* c : choices) {
    if (s == c) return s;
    list += std::string(list.empty() ? "" : ", ") + "\"" + c + "\"";
  }
  Fail(key, "expected one of " + list + ", found \"" + s + "\"");
}

std::string JsonReader::ChoiceOr(const char* key, const std::string& fallback,
                                 std::initializer_list<const char*> choices) const {
  return Has(key) ? Choice(key, choices) : fallback;
}

bool JsonReader::BoolOr(const char* key, bool fallback) const {
  if (!Has(key)) return fallback;
  const nlohmann::json& v = Get(key);
  if (!v.is_boolean()) Fail(key, "expected true or false, found " + DescribeJson(v));
  return v.get<bool>();
}

void JsonReader::NumberArray(const char* key, double* out, std::size_t count, double min, double max) const {
  const nlohmann::json& v = Get(key);
  if (!v.is_array() || v.size() != count) {
    Fail(key, "expected an array of " + std::to_string(count) + " numbers, found " + DescribeJson(v));
  }
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = CheckNumber(v[i], KeyPath(key) + "[" + std::to_string(i) + "]", min, max);
  }
}

JsonReader JsonReader::Object(const char* key) const {
  const nlohmann::json& v = Get(key);
  if (!v.is_object()) Fail(key, "expected an object, found " + DescribeJson(v));
  return JsonReader(v, file_, KeyPath(key));
}

JsonReader JsonReader::Array(const char* key) const {
  const nlohmann::json& v = Get(key);
  if (!v.is_array()) Fail(key, "expected an array, found " + DescribeJson(v));
  return JsonReader(v, file_, KeyPath(key));
}

std::size_t JsonReader::Size() const {
  if (!node_.is_array()) Fail("expected an array, found " + DescribeJson(node_));
  return node_.size();
}

JsonReader JsonReader::At(std::size_t index) const {
  if (!node_.is_array() || index >= node_.size()) Fail("index " + std::to_string(index) + " out of range");
  return JsonReader(node_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

double JsonReader::NumberAt(std::size_t index, double min, double max) const {
  if (!node_.is_array() || index >= node_.size()) Fail("index " + std::to_string(index) + " out of range");
  return CheckNumber(node_[index], path_ + "[" + std::to_string(index) + "]", min, max);
}

}  // namespace tools
