// Strict JSON parsing (docs/formats.md, Strictness): every problem is an InputError
// "SOURCE: PATH: message" — syntax with line and column, numbers beyond double, repeated keys,
// nesting beyond kMaxJsonDepth — and files that are not regular files are refused.
#include <gtest/gtest.h>

#include <atomic>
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
}

// A text that ends early is said at its end with what is left open and that value's path: once
// "planners: " for a file that lost its final '}' (planners was complete), and "line 2" for a
// file of one blank line.
TEST(JsonStrict, TextEndingEarlyIsSaidAtItsEnd) {
  EXPECT_EQ(
      message("{\"a\": 1,\n \"planners\": [{\"t\": 1}]\n"),
      "f.json: malformed JSON at line 2, column 24: unexpected end of file (an unclosed '{')");
  EXPECT_EQ(
      message("{\"a\": [1, 2"),
      "f.json: a: malformed JSON at line 1, column 12: unexpected end of file (an unclosed '[')");
  EXPECT_EQ(message("{\"a\": \"abc"),
            "f.json: malformed JSON at line 1, column 11: unexpected end of file (an unclosed "
            "string)");
  EXPECT_EQ(message("-"), "f.json: malformed JSON at line 1, column 2: unexpected end of file");
  EXPECT_EQ(message(""), "f.json: empty file (no JSON value)");
  EXPECT_EQ(message(" \n"), "f.json: empty file (no JSON value)");
  EXPECT_EQ(message("\n\t \r\n"), "f.json: empty file (no JSON value)");
}

TEST(JsonStrict, SyntaxErrorsAreDescribedInOurWords) {
  // What the parser met, with a hint for the usual mistakes; never the JSON library's wording.
  const auto after = [](const std::string& text) {
    const std::string m = message(text);
    const auto k = m.find(": ", m.find("column"));
    return k == std::string::npos ? m : m.substr(k + 2);
  };
  const std::string nan_hint = " (NaN and Infinity are not JSON numbers: write a finite number)";
  EXPECT_EQ(after(R"({"seed": NaN})"), "'NaN' is not a JSON value" + nan_hint);
  EXPECT_EQ(after(R"({"r": -Infinity})"), "'-Infinity' is not a JSON value" + nan_hint);
  EXPECT_EQ(after(R"({"a": [1, 2,]})"),
            "unexpected ']' (a comma before it: JSON allows no trailing comma)");
  EXPECT_EQ(after(R"({"a": 1,})"),
            "unexpected '}' (a comma before it: JSON allows no trailing comma)");
  EXPECT_EQ(after(R"({'a': 1})"), "unexpected ''' (JSON strings take double quotes)");
  EXPECT_EQ(after("{\"a\": 1 // seconds\n}"), "unexpected '/' (JSON has no comments)");
  EXPECT_EQ(after(R"({"a": tru})"), "'tru' is not a JSON value");
  EXPECT_EQ(after(R"({"a": [1, 2)"), "unexpected end of file (an unclosed '[')");
  EXPECT_EQ(after(R"({"a": "abc)"), "unexpected end of file (an unclosed string)");
  EXPECT_EQ(after(""), "f.json: empty file (no JSON value)");  // once "... (an unclosed '[', ...)"
  EXPECT_EQ(after(" \n\t"), "f.json: empty file (no JSON value)");
  // Once "a string holds a raw control character or a bad escape".
  EXPECT_EQ(after("{\"a\": \"x\xffy\"}"), "invalid UTF-8 at byte 9 (JSON text is UTF-8)");
  EXPECT_EQ(after("{\"a\": \"caf\xc3\"}"), "invalid UTF-8 at byte 11 (JSON text is UTF-8)");
  EXPECT_EQ(after("\xef\xbb"), "invalid UTF-8 at byte 1 (JSON text is UTF-8)");
  EXPECT_EQ(message("{\"a\": \"caf\xc3\xa9\"}"), "accepted");  // well-formed: fine
  EXPECT_EQ(after(R"({"a": 1 "b": 2})"), "unexpected '\"' (a missing ',' or ':' before it?)");
  EXPECT_EQ(after("{\"a\": \"x\ny\"}"), "a string holds a raw control character or a bad escape");
  for (const char* text : {R"({"seed": NaN})", R"({"a": [1, 2,]})", R"({"a": 1 "b": 2})", ""})
    EXPECT_EQ(message(text).find("syntax error"), std::string::npos) << message(text);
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

/// "[{"i": 0, "p": [0, 1.5]}, {"i": 1, ...}, ...]": n objects in one array, as a world file holds
/// its obstacles.
std::string objects(size_t n, const std::string& last_member = "") {
  std::string s = "[";
  for (size_t i = 0; i < n; ++i) {
    const std::string k = std::to_string(i);
    s += (i ? ", " : "") + std::string("{\"i\": ") + k + ", \"p\": [" + k + ", 1.5]" +
         (i + 1 == n ? last_member : "") + "}";
  }
  return s + "]";
}

// The parse is linear in the element count: the handler's events (each constant work but for a
// key's look-up in its own object) grow with the elements, 4 times the elements 4 times the
// events. (nlohmann's callback parser, used before, scanned the whole parent array at the end
// of every object: 300 000 obstacles took half a minute.)
TEST(JsonStrict, ParseWorkIsLinearInTheElementCount) {
  JsonParseStats small, large;
  (void)parseJson(objects(1000), "f", &small);
  (void)parseJson(objects(4000), "f", &large);
  // 2 events for the outer array, 9 per object ({, key, value, key, [, value, value, ], }).
  EXPECT_EQ(small.events, 2u + 9u * 1000u);
  EXPECT_EQ(large.events - 2, 4 * (small.events - 2));
}

// A document of a million objects (the largest world `rmpbench world` writes) is read whole, and
// its checks hold to the last element: a repeated key there is named with its index.
TEST(JsonStrict, AMillionObjectsAreReadAndChecked) {
  const size_t n = 1000000;
  const nlohmann::json doc = parseJson(objects(n), "big.json");
  ASSERT_TRUE(doc.is_array());
  ASSERT_EQ(doc.size(), n);
  EXPECT_EQ(doc[0]["i"], 0);
  EXPECT_EQ(doc[n - 1]["i"], n - 1);
  EXPECT_EQ(doc[n - 1]["p"][1], 1.5);
  EXPECT_EQ(message(objects(n, ", \"i\": 2")), "f.json: [999999].i: duplicate key");
}

// Once the stop flag is set (a run's Ctrl-C), a long read ends with ReadStopped, no InputError,
// within a few thousand values; a short document still reads.
TEST(JsonStrict, StopFlagEndsALongRead) {
  std::atomic<bool> stop{false};
  setJsonReadStop(&stop);
  EXPECT_EQ(parseJson(objects(10000), "f").size(), 10000u);  // not set: read whole
  stop.store(true);
  EXPECT_THROW((void)parseJson(objects(10000), "f"), ReadStopped);
  EXPECT_EQ(parseJson(objects(10), "f").size(), 10u);  // fewer values than between two looks
  std::string why;
  nlohmann::json j;
  EXPECT_THROW((void)tryParseJson(objects(10000), j, &why), ReadStopped);
  setJsonReadStop(nullptr);
  EXPECT_EQ(parseJson(objects(10000), "f").size(), 10000u);
}

}  // namespace
}  // namespace rmpbench
