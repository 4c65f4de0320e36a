#pragma once
/// \file
/// JSON Schema validation (the draft 2020-12 keywords gprmap's schemas use) and the schemas of
/// `schemas/`, embedded in the library at build time so that an installed binary needs no source
/// tree. Supported keywords: type (including lists), enum, const, properties, required,
/// additionalProperties (bool or schema), items, minItems, maxItems, minimum, maximum,
/// exclusiveMinimum, exclusiveMaximum, minLength, pattern-free strings, oneOf, anyOf, allOf,
/// $ref to "#/$defs/NAME", and annotations (title, description, default, $schema, $id, $comment)
/// that are ignored. An unsupported keyword in a schema is an error, so a schema never silently
/// checks less than it says.

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace gprmap {

/// Checks `document` against `schema`; throws FormatError("<what>: <json pointer>: <why>") at the
/// first violation, e.g. "chain.json: /1/low_mhz: must be >= 0, got -5".
void validateJson(const nlohmann::json& document, const nlohmann::json& schema,
                  const std::string& what);

/// The JSON document `schemas/<name>` (a schema such as "processing_chain.schema.json", or a data
/// file kept there such as "classes.json") as embedded at build time; throws ConfigError if there
/// is none of that name.
const nlohmann::json& embeddedSchema(const std::string& name);

/// Values nested deeper than this are refused (a FormatError, not a stack overflow in whatever
/// walks the document next); gprmap's own files nest a few levels.
constexpr int kMaxJsonDepth = 64;

/// Reads a JSON file (core/input_file.h's checks first). Throws IoError (missing, a folder, not a
/// regular file), FormatError (malformed JSON, with line and column; nesting beyond
/// kMaxJsonDepth).
nlohmann::json readJsonFile(const std::string& path);

/// readJsonFile, then validated against the embedded schema `schema_name`; FormatError naming
/// the file and the first violation.
nlohmann::json readValidatedJson(const std::string& path, const std::string& schema_name);

}  // namespace gprmap
