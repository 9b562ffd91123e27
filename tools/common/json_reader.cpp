#include "tools/common/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <sstream>
#include <utility>
#include <vector>

#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace tools {
namespace {

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// "line 3, column 7" of the character before byte offset `consumed` (the
// last one the lexer read), as an editor shows it.
std::string LineColumn(const std::string& text, std::size_t consumed) {
  std::size_t line = 1, column = 1;
  const std::size_t end = consumed == 0 ? 0 : std::min<std::size_t>(consumed - 1, text.size());
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// Counts the characters nlohmann's lexer has read, so that the SAX events
// below can say where they are: the lexer reads a container's opening
// bracket and a key's closing quote last before it reports them.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, std::size_t* consumed) : p_(p), consumed_(consumed) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    ++*consumed_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator before = *this;
    ++*this;
    return before;
  }
  bool operator==(const CountingIterator& other) const { return p_ == other.p_; }
  bool operator!=(const CountingIterator& other) const { return p_ != other.p_; }

 private:
  const char* p_;
  std::size_t* consumed_;
};

// Builds the document like nlohmann's own DOM parser, and refuses what that
// parser accepts silently or reports without a location: a key twice in one
// object (the last would win unseen), nesting deep enough to exhaust the
// stack of the recursive code that later walks the document (dump(), the
// machine identity hash), and numbers beyond a double.
class StrictDomBuilder {
 public:
  StrictDomBuilder(nlohmann::json& root, const std::string& text, const std::string& file, const std::size_t& consumed)
      : root_(root), text_(text), file_(file), consumed_(consumed) {}

  bool null() { return Put(nullptr); }
  bool boolean(bool v) { return Put(v); }
  bool number_integer(nlohmann::json::number_integer_t v) { return Put(v); }
  bool number_unsigned(nlohmann::json::number_unsigned_t v) { return Put(v); }
  bool number_float(nlohmann::json::number_float_t v, const nlohmann::json::string_t&) { return Put(v); }
  bool string(nlohmann::json::string_t& v) { return Put(std::move(v)); }
  bool binary(nlohmann::json::binary_t& v) { return Put(nlohmann::json::binary(std::move(v))); }

  bool start_object(std::size_t) { return Open(nlohmann::json::object()); }
  bool start_array(std::size_t) { return Open(nlohmann::json::array()); }
  bool end_object() { return Close(); }
  bool end_array() { return Close(); }

  bool key(nlohmann::json::string_t& k) {
    nlohmann::json& object = *open_.back();
    if (object.contains(k)) {
      const std::string in = paths_.back().empty() ? std::string("at the top level") : "in " + paths_.back();
      throw ToolError(file_, LineColumn(text_, OpeningQuote(consumed_)),
                      "duplicate key \"" + k + "\" " + in + "; each key may appear only once in an object");
    }
    key_ = k;
    slot_ = &object[k];  // std::map nodes stay put while siblings are added
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::json::exception& e) {
    constexpr int kNumberOverflow = 406;  // nlohmann's out_of_range.406
    if (e.id == kNumberOverflow) {
      // Point at the number's first character (position is past its last).
      const std::size_t start = position >= last_token.size() ? position - last_token.size() + 1 : position;
      throw ToolError(file_, LineColumn(text_, start),
                      "number out of range: " + last_token +
                          " does not fit a double (magnitude at most 1.8e308); no input field accepts it");
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    throw ToolError(file_, LineColumn(text_, position), "invalid JSON: " + what);
  }

 private:
  // Where the next value goes: the root, the end of the open array, or the
  // slot of the last key.
  nlohmann::json* Place(nlohmann::json v) {
    if (open_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    nlohmann::json& parent = *open_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      return &parent.back();
    }
    *slot_ = std::move(v);
    return slot_;
  }

  // The offset (one past, as `consumed`) of the opening quote of the string
  // whose closing quote the lexer read last: the nearest quote before it
  // that no backslash escapes.
  std::size_t OpeningQuote(std::size_t consumed) const {
    std::size_t i = std::min(consumed, text_.size());
    if (i < 2) return consumed;
    for (i -= 2; i > 0; --i) {
      if (text_[i] != '"') continue;
      std::size_t backslashes = 0;
      while (backslashes < i && text_[i - 1 - backslashes] == '\\') ++backslashes;
      if (backslashes % 2 == 0) break;
    }
    return i + 1;
  }

  std::string ChildPath() const {
    if (open_.empty()) return "";
    const std::string& parent = paths_.back();
    if (open_.back()->is_array()) return parent + "[" + std::to_string(open_.back()->size()) + "]";
    return parent.empty() ? key_ : parent + "." + key_;
  }

  bool Put(nlohmann::json v) {
    Place(std::move(v));
    return true;
  }

  bool Open(nlohmann::json container) {
    if (open_.size() >= kMaxJsonDepth) {
      throw ToolError(file_, LineColumn(text_, consumed_),
                      "objects and arrays nested more than " + std::to_string(kMaxJsonDepth) +
                          " deep; the description formats need a handful of levels");
    }
    std::string path = ChildPath();
    open_.push_back(Place(std::move(container)));
    paths_.push_back(std::move(path));
    return true;
  }

  bool Close() {
    open_.pop_back();
    paths_.pop_back();
    return true;
  }

  nlohmann::json& root_;
  const std::string& text_;
  const std::string& file_;
  const std::size_t& consumed_;
  std::vector<nlohmann::json*> open_;  // the open containers, outermost first
  std::vector<std::string> paths_;     // their key paths, for messages
  std::string key_;
  nlohmann::json* slot_ = nullptr;
};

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
  nlohmann::json root;
  std::size_t consumed = 0;
  StrictDomBuilder builder(root, text, file, consumed);
  nlohmann::json::sax_parse(CountingIterator(text.data(), &consumed),
                            CountingIterator(text.data() + text.size(), nullptr), &builder,
                            nlohmann::json::input_format_t::json, /*strict=*/true, /*ignore_comments=*/false);
  return root;
}

nlohmann::json JsonReader::ParseFile(const std::string& path) { return ParseText(ReadTextFile(path), path); }

JsonReader::JsonReader(const nlohmann::json& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {}

std::string JsonReader::KeyPath(const char* key) const { return path_.empty() ? std::string(key) : path_ + "." + key; }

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
    throw ToolError(
        file_, where,
        "expected a number in [" + FormatNumber(min) + ", " + FormatNumber(max) + "], found " + DescribeJson(v));
  }
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < min || d > max) {
    throw ToolError(file_, where,
                    "out of range: expected a number in [" + FormatNumber(min) + ", " + FormatNumber(max) +
                        "], found " + FormatNumber(d));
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
    Fail(key,
         "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], found " + DescribeJson(v));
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
