// Strict reading of JSON description files (site, machine, scenario):
// unknown keys, wrong types and out-of-range numbers are errors that name
// the file and the key path ("obstacles[2].size[1]"), what was expected and
// what was found. Syntax errors, duplicate keys, numbers beyond a double
// and nesting deeper than kMaxJsonDepth name the line and column.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

namespace tools {

// Deepest nesting of objects and arrays a description may have (the formats
// need about five levels). It bounds the recursion of everything that walks a
// parsed document, such as dump() for the machine identity.
inline constexpr std::size_t kMaxJsonDepth = 64;

class JsonReader {
 public:
  // Parses a whole file; throws ToolError with line and column on bad syntax,
  // a duplicate key, a number out of a double's range or too deep nesting.
  static nlohmann::json ParseFile(const std::string& path);
  static nlohmann::json ParseText(const std::string& text, const std::string& file_for_errors);

  JsonReader(const nlohmann::json& node, std::string file, std::string path);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const nlohmann::json& node() const { return node_; }

  // Every key of this object must be in `allowed`.
  void RequireKeys(std::initializer_list<const char*> allowed) const;
  bool Has(const char* key) const;

  double Number(const char* key, double min, double max) const;
  double NumberOr(const char* key, double fallback, double min, double max) const;
  std::int64_t Integer(const char* key, std::int64_t min, std::int64_t max) const;
  std::int64_t IntegerOr(const char* key, std::int64_t fallback, std::int64_t min, std::int64_t max) const;
  std::string String(const char* key) const;
  std::string StringOr(const char* key, const std::string& fallback) const;
  // One of `choices`.
  std::string Choice(const char* key, std::initializer_list<const char*> choices) const;
  std::string ChoiceOr(const char* key, const std::string& fallback, std::initializer_list<const char*> choices) const;
  bool BoolOr(const char* key, bool fallback) const;
  // A fixed-length array of numbers, each in [min, max].
  void NumberArray(const char* key, double* out, std::size_t count, double min, double max) const;

  JsonReader Object(const char* key) const;
  JsonReader Array(const char* key) const;
  std::size_t Size() const;                // this node must be an array
  JsonReader At(std::size_t index) const;  // element of this array
  double NumberAt(std::size_t index, double min, double max) const;

  // Throws ToolError at this node (or at node.key).
  [[noreturn]] void Fail(const std::string& message) const;
  [[noreturn]] void Fail(const char* key, const std::string& message) const;

 private:
  std::string KeyPath(const char* key) const;
  const nlohmann::json& Get(const char* key) const;
  double CheckNumber(const nlohmann::json& v, const std::string& where, double min, double max) const;

  const nlohmann::json& node_;
  std::string file_;
  std::string path_;
};

// "string \"abc\"", "number 3", "array", ... for "found ..." messages.
std::string DescribeJson(const nlohmann::json& v);

}  // namespace tools
