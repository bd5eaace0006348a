// Strict JSON parsing (docs/formats.md, Strictness): every problem is an InputError
// "SOURCE: PATH: message" — syntax with line and column, numbers beyond double, repeated keys,
// nesting beyond kMaxJsonDepth — and files that are not regular files are refused.
#include <gtest/gtest.h>

#include <string>

#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"

namespace rmpbench {
namespace {

std::string message(const std::string& text) {
  try {
    (void)parseJson(text, "f.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

std::string nested(int depth) {
  return std::string(static_cast<size_t>(depth), '[') +
         std::string(static_cast<size_t>(depth), ']');
}

TEST(JsonStrict, ValidDocumentsParse) {
  EXPECT_EQ(message(R"({"a": [1, {"b": 2}], "c": {"a": 3}})"),
            "accepted");  // same key, other objects
  EXPECT_EQ(message(nested(kMaxJsonDepth)), "accepted");
  EXPECT_EQ(parseJson("1.7976931348623157e308", "f").get<double>(), 1.7976931348623157e308);
}

TEST(JsonStrict, SyntaxErrorNamesPathLineAndColumn) {
  EXPECT_EQ(message("{\"a\": {\"b\": [1,\n  2]]}")
                .rfind("f.json: a.b: malformed JSON at line 2, column 5: ", 0),
            0u)
      << message("{\"a\": {\"b\": [1,\n  2]]}");
  EXPECT_EQ(message("").rfind("f.json: malformed JSON at line 1, column 1", 0), 0u) << message("");
}

TEST(JsonStrict, NumberBeyondDoubleNamesItsPath) {
  EXPECT_EQ(message(R"({"g": {"c": [{"r": 1}, {"r": 1e400}]}})"),
            "f.json: g.c[1].r: number out of range (beyond +-1.8e308)");
  EXPECT_EQ(message("-1e999"), "f.json: number out of range (beyond +-1.8e308)");
}

TEST(JsonStrict, DuplicateKeyIsAnError) {
  EXPECT_EQ(message(R"({"a": 1, "b": {"x": 1, "x": 2}})"), "f.json: b.x: duplicate key");
  EXPECT_EQ(message(R"({"a": 1, "a": 1})"), "f.json: a: duplicate key");
}

TEST(JsonStrict, NestingBeyondTheLimitIsAnError) {
  const std::string m = message(nested(kMaxJsonDepth + 1));
  EXPECT_NE(m.find("nested deeper than 256 levels"), std::string::npos) << m;
  EXPECT_LT(m.size(), 200u) << "long paths are shortened";
  EXPECT_NE(message(nested(100000)).find("nested deeper"), std::string::npos);
}

TEST(JsonStrict, TryParseJsonReportsWithoutThrowing) {
  nlohmann::json j;
  std::string why;
  EXPECT_TRUE(tryParseJson(R"({"a": 1})", j, &why));
  EXPECT_EQ(j["a"], 1);
  EXPECT_FALSE(tryParseJson(R"({"a": 1, "a": 2})", j, &why));
  EXPECT_EQ(why, "JSON: a: duplicate key");
}

TEST(JsonStrict, OnlyRegularFilesAreRead) {
  const auto fileMessage = [](const std::string& path) -> std::string {
    try {
      (void)readJsonFile(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(fileMessage("/dev/zero"), "/dev/zero: not a regular file");
  EXPECT_EQ(fileMessage("/"), "/: is a directory, not a JSON file");
  EXPECT_EQ(fileMessage("/nonexistent/x.json"),
            "/nonexistent/x.json: cannot open file (no such file)");
}

}  // namespace
}  // namespace rmpbench
