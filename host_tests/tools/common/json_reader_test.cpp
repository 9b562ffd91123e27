// The one JSON reader of the host tools: hostile documents end in a located
// ToolError (file, line, column), never in a crash or an unlocated
// nlohmann exception.
#include "tools/common/json_reader.hpp"

#include <gtest/gtest.h>

#include <string>

#include "tools/common/tool_error.hpp"

namespace tools {
namespace {

// The message of parsing `text`, or "" when it parses.
std::string ErrorOf(const std::string& text) {
  try {
    (void)JsonReader::ParseText(text, "in.json");
  } catch (const ToolError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

TEST(JsonReaderTest, ParsesWhatNlohmannParses) {
  const std::string text =
      R"({"a": [1, -2, 3.5, 18446744073709551615, true, null, "s"], "b": {"c": {"d": []}}, "e": {}})";
  EXPECT_EQ(JsonReader::ParseText(text, "in.json"), nlohmann::json::parse(text));
  EXPECT_EQ(JsonReader::ParseText("[[1], [2, [3]]]", "in.json"), nlohmann::json::parse("[[1], [2, [3]]]"));
  EXPECT_EQ(JsonReader::ParseText("  7 ", "in.json"), nlohmann::json(7));
  // Underflow is not an error: 1e-400 is 0 as near as a double can say.
  EXPECT_EQ(JsonReader::ParseText("[1e-400]", "in.json")[0].get<double>(), 0.0);
}

TEST(JsonReaderTest, DeepNestingIsRefusedWithTheLimitAndTheLine) {
  // 100 000 levels overflowed the stack of dump() (the machine identity).
  const std::string deep = "{\"x\":\n" + std::string(100000, '[') + std::string(100000, ']') + "}";
  const std::string msg = ErrorOf(deep);
  EXPECT_CONTAINS(msg, "in.json: line 2, column " + std::to_string(kMaxJsonDepth));
  EXPECT_CONTAINS(msg, "nested more than " + std::to_string(kMaxJsonDepth) + " deep");
}

TEST(JsonReaderTest, NestingUpToTheLimitIsAccepted) {
  const std::size_t n = kMaxJsonDepth;
  EXPECT_EQ(ErrorOf(std::string(n, '[') + std::string(n, ']')), "");
  EXPECT_NE(ErrorOf(std::string(n + 1, '[') + std::string(n + 1, ']')), "");
  // Objects count as well as arrays.
  std::string objects;
  for (std::size_t i = 0; i <= n; ++i) objects += "{\"k\":";
  objects += "1";  // two appends: GCC 12's -Wrestrict misreads "1" + std::string at -O2
  objects.append(n + 1, '}');
  EXPECT_CONTAINS(ErrorOf(objects), "nested more than");
}

TEST(JsonReaderTest, NumberBeyondADoubleIsLocated) {
  // Was "[json.exception.out_of_range.406] number overflow", with no file.
  const std::string msg = ErrorOf("{\n  \"size\": [1, 1e400, 2]\n}");
  EXPECT_CONTAINS(msg, "in.json: line 2, column 15: number out of range: 1e400");
  EXPECT_EQ(msg.find("json.exception"), std::string::npos) << msg;
  EXPECT_CONTAINS(ErrorOf("[-1e400]"), "number out of range: -1e400");
  std::string huge = "1";
  huge.append(400, '0');
  EXPECT_CONTAINS(ErrorOf(huge), "number out of range");
}

TEST(JsonReaderTest, DuplicateKeysAreRefusedWithPathAndLine) {
  const std::string msg = ErrorOf("{\n  \"a\": 1,\n  \"b\": [{\"k\": 1,\n  \"k\": 2}]\n}");
  EXPECT_CONTAINS(msg, "in.json: line 4, column 3: duplicate key \"k\" in b[0]");
  EXPECT_CONTAINS(ErrorOf(R"({"name": "x", "name": "y"})"), "duplicate key \"name\" at the top level");
  EXPECT_CONTAINS(ErrorOf(R"({"o": {"p": {"q": 1, "q": 1}}})"), "duplicate key \"q\" in o.p");
  // The same key in different objects is fine; escapes are decoded first.
  EXPECT_EQ(ErrorOf(R"({"a": {"k": 1}, "b": {"k": 2}, "k": 3})"), "");
  EXPECT_CONTAINS(ErrorOf(R"({"k": 1, "\u006b": 2})"), "duplicate key \"k\"");
}

TEST(JsonReaderTest, SyntaxErrorsKeepLineAndColumn) {
  const std::string msg = ErrorOf("{\n  \"a\": 1,,\n}");
  EXPECT_CONTAINS(msg, "in.json: line 2, column 10: invalid JSON: syntax error");
  EXPECT_CONTAINS(ErrorOf(""), "in.json: line 1, column 1: invalid JSON");
  EXPECT_CONTAINS(ErrorOf("{} {}"), "invalid JSON");  // trailing content
  EXPECT_CONTAINS(ErrorOf("[1, 2"), "invalid JSON");
}

}  // namespace
}  // namespace tools
