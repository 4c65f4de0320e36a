// The JSON Schema validator on the keywords gprmap's schemas use.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"

namespace gprmap {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

const json kSchema = json::parse(R"({
  "type": "object",
  "required": ["name", "radius_m"],
  "additionalProperties": false,
  "properties": {
    "name": {"type": "string", "minLength": 1},
    "radius_m": {"type": "number", "exclusiveMinimum": 0, "maximum": 10},
    "count": {"type": "integer", "minimum": 1},
    "kind": {"enum": ["pipe", "cable"]},
    "tags": {"type": "array", "items": {"type": "string"}, "maxItems": 2},
    "where": {"$ref": "#/$defs/point"},
    "shape": {"oneOf": [{"const": "round"}, {"type": "number"}]}
  },
  "$defs": {"point": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3}},
  "if": {"properties": {"kind": {"const": "cable"}}, "required": ["kind"]},
  "then": {"properties": {"radius_m": {"maximum": 0.05}}}
})");

std::string errorOf(const json& doc) {
  try {
    validateJson(doc, kSchema, "x.json");
  } catch (const FormatError& e) {
    return e.what();
  }
  return "valid";
}

TEST(JsonSchema, AcceptsValidDocuments) {
  EXPECT_EQ(errorOf({{"name", "a"}, {"radius_m", 0.2}}), "valid");
  EXPECT_EQ(errorOf({{"name", "a"},
                     {"radius_m", 1},
                     {"count", 3},
                     {"kind", "pipe"},
                     {"tags", {"x", "y"}},
                     {"where", {1, 2, 3}},
                     {"shape", "round"}}),
            "valid");
  EXPECT_EQ(errorOf({{"name", "a"}, {"radius_m", 1}, {"count", 2.0}}), "valid");  // integral number
}

TEST(JsonSchema, NamesThePointerAndTheRule) {
  EXPECT_THAT(errorOf({{"radius_m", 1}}), HasSubstr("x.json: /: required field 'name' is missing"));
  EXPECT_THAT(errorOf({{"name", "a"}, {"radius_m", 0}}),
              HasSubstr("/radius_m: must be > 0, got 0"));
  EXPECT_THAT(errorOf({{"name", "a"}, {"radius_m", 11}}), HasSubstr("/radius_m: must be <= 10"));
  EXPECT_THAT(errorOf({{"name", "a"}, {"radius_m", 1}, {"extra", 1}}),
              HasSubstr("unknown field 'extra'"));
  EXPECT_THAT(errorOf({{"name", ""}, {"radius_m", 1}}), HasSubstr("/name: must have at least 1"));
  EXPECT_THAT(errorOf({{"name", "a"}, {"radius_m", 1}, {"count", 1.5}}),
              HasSubstr("/count: must be of type integer"));
  EXPECT_THAT(errorOf({{"name", "a"}, {"radius_m", 1}, {"kind", "rope"}}),
              HasSubstr("/kind: must be one of"));
  EXPECT_THAT(errorOf({{"name", "a"}, {"radius_m", 1}, {"tags", {"a", 2}}}),
              HasSubstr("/tags/1: must be of type string"));
  EXPECT_THAT(errorOf({{"name", "a"}, {"radius_m", 1}, {"tags", {"a", "b", "c"}}}),
              HasSubstr("at most 2 items"));
  EXPECT_THAT(errorOf({{"name", "a"}, {"radius_m", 1}, {"where", {1, 2}}}),
              HasSubstr("/where: needs at least 3"));
  EXPECT_THAT(errorOf({{"name", "a"}, {"radius_m", 1}, {"shape", "square"}}), HasSubstr("/shape"));
  EXPECT_THAT(errorOf({{"name", "a"}, {"radius_m", 1}, {"kind", "cable"}}),
              HasSubstr("/radius_m: must be <= 0.05"));
}

TEST(JsonSchema, RefusesKeywordsItDoesNotImplement) {
  const json schema = {{"type", "string"}, {"pattern", "^a"}};
  EXPECT_THROW(validateJson("abc", schema, "s"), ConfigError);
  EXPECT_THROW(embeddedSchema("nonexistent.schema.json"), ConfigError);
}

}  // namespace
}  // namespace gprmap
