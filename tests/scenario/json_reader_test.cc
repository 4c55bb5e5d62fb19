#include "core/scenario/json_reader.h"

#include <gtest/gtest.h>

#include <string>

namespace apfplan::scenario_json {
namespace {

InputError error_of_parse(const std::string& text) {
  try {
    parse_strict(text);
  } catch (const InputError& e) {
    return e;
  }
  return {"(parsed)", ""};
}

TEST(JsonReader, PointerTokensAreEscapedPerRfc6901) {
  EXPECT_EQ(escape_pointer_token("a/b~c"), "a~1b~0c");
  EXPECT_EQ(escape_pointer_token("~1"), "~01");
  EXPECT_EQ(append_pointer("/", "x"), "/x");
  EXPECT_EQ(append_pointer("/x", "0"), "/x/0");
  EXPECT_EQ(append_pointer("/", ""), "/");  // the key "" of the root is "/" too (RFC 6901)
}

TEST(JsonReader, NestingUpTo64LevelsParses) {
  const std::string ok = std::string(64, '[') + std::string(64, ']');
  EXPECT_NO_THROW(parse_strict(ok));
  const InputError e = error_of_parse(std::string(65, '[') + std::string(65, ']'));
  EXPECT_EQ(e.message, "nesting deeper than 64 levels of objects and arrays");
  // The 65th array is the element 0 of the 64th: 64 tokens.
  std::string pointer;
  for (int i = 0; i < 64; ++i) pointer += "/0";
  EXPECT_EQ(e.pointer, pointer);
}

TEST(JsonReader, SyntaxErrorPointerIsTheValueBeingParsed) {
  EXPECT_EQ(error_of_parse("{\"a\": [1, 2, {\"b\": tru}]}").pointer, "/a/2/b");
  // After a complete member the pointer is the enclosing object again.
  EXPECT_EQ(error_of_parse("{\"a\": {\"b\": 1,}}").pointer, "/a");
  EXPECT_EQ(error_of_parse("{\"a\": [1, 2, ]}").pointer, "/a");
  EXPECT_EQ(error_of_parse("[1, 2").pointer, "/");
  EXPECT_EQ(error_of_parse("{\"a\": 1} x").pointer, "/");
  const InputError e = error_of_parse("{\n  \"a\": 1,\n  \"b\": @\n}");
  EXPECT_EQ(e.pointer, "/b");
  EXPECT_EQ(e.message.rfind("invalid JSON at line 3, column ", 0), 0u) << e.message;
}

TEST(JsonReader, DuplicateKeysAreFoundInNestedObjectsAndArrays) {
  EXPECT_EQ(error_of_parse("{\"a\": 1, \"a\": 1}").pointer, "/a");
  EXPECT_EQ(error_of_parse("{\"x\": [{}, {\"k\": 1, \"j\": 2, \"k\": 3}]}").pointer, "/x/1/k");
  // The same key in sibling objects is fine.
  EXPECT_NO_THROW(parse_strict("{\"x\": [{\"k\": 1}, {\"k\": 2}], \"y\": {\"k\": 3}}"));
}

TEST(JsonReader, SanitizeKeepsOnePrintableLine) {
  EXPECT_EQ(sanitize("a\nb\tc\x01\xc3\xa9", 100), "a b c???");
  EXPECT_EQ(sanitize(std::string(50, 'x'), 10), "xxxxxxx...");
  EXPECT_EQ(describe(nlohmann::json("NaN")), "string \"NaN\"");
  EXPECT_EQ(describe(nlohmann::json(nullptr)), "null");
  EXPECT_EQ(describe(nlohmann::json(-1.5)), "-1.5");
  EXPECT_EQ(describe(nlohmann::json(12)), "12");
  EXPECT_EQ(describe(nlohmann::json::array()), "array");
}

TEST(JsonReader, BoundsNameTheSideThatWasCrossed) {
  const nlohmann::json doc = {{"w", -1.5}, {"n", 3}, {"f", 2.5}, {"b", true}};
  const JsonReader r(doc, "/");
  auto message = [&](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.pointer + ": " + e.message;
    }
    return std::string("(ok)");
  };
  EXPECT_EQ(message([&] { r.required_number("w", Bound::above(0.0, 10.0, "m")); }),
            "/w: must be > 0 m (got -1.5)");
  EXPECT_EQ(message([&] { r.required_number("w", Bound::closed(-1.0, 10.0, "m/s")); }),
            "/w: must be >= -1 m/s (got -1.5)");
  EXPECT_EQ(message([&] { r.required_number("n", Bound::closed(0.0, 2.0, "1")); }),
            "/n: must be <= 2 (got 3)");
  EXPECT_EQ(message([&] { r.required_integer("f", 0, 10); }), "/f: must be an integer (got 2.5)");
  EXPECT_EQ(message([&] { r.required_integer("n", 0, 10); }), "(ok)");
  EXPECT_EQ(message([&] { r.required_number("b", Bound::closed(0.0, 2.0, "1")); }),
            "/b: must be a number (got true)");
  EXPECT_EQ(message([&] { r.required("zz"); }), "/: missing required key 'zz'");
  EXPECT_EQ(message([&] {
              r.check_keys({"w", "n", "f"});
            }),
            "/b: unknown key (expected one of w, n, f)");
}

}  // namespace
}  // namespace apfplan::scenario_json
