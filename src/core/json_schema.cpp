#include "gprmap/core/json_schema.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "embedded_schemas.h"
#include "gprmap/core/error.h"
#include "gprmap/core/input_file.h"
#include "gprmap/core/text.h"

namespace gprmap {
namespace {

using nlohmann::json;

/// A value as an error message quotes it: its JSON, cut to 60 characters.
std::string brief(const json& value) { return text::clipped(value.dump(), 60); }

class Validator {
 public:
  Validator(const json& root, std::string what) : root_(root), what_(std::move(what)) {}

  void check(const json& doc, const json& schema, const std::string& ptr) const {
    if (schema.is_boolean()) {
      if (!schema.get<bool>()) fail(ptr, "is not allowed here");
      return;
    }
    if (!schema.is_object())
      throw ConfigError(fmt::format("{}: schema at {} is not an object", what_, ptr));
    for (const auto& [key, value] : schema.items()) {
      if (key == "$ref") {
        check(doc, resolve(value.get<std::string>()), ptr);
      } else if (key == "type") {
        checkType(doc, value, ptr);
      } else if (key == "enum") {
        bool found = false;
        for (const json& v : value) found = found || v == doc;
        if (!found) fail(ptr, fmt::format("must be one of {}, got {}", value.dump(), brief(doc)));
      } else if (key == "const") {
        if (doc != value) fail(ptr, fmt::format("must be {}, got {}", value.dump(), brief(doc)));
      } else if (key == "properties") {
        if (!doc.is_object()) continue;
        for (const auto& [name, sub] : value.items()) {
          if (doc.contains(name)) check(doc.at(name), sub, ptr + "/" + name);
        }
      } else if (key == "required") {
        if (!doc.is_object()) continue;
        for (const json& name : value) {
          if (!doc.contains(name.get<std::string>())) {
            fail(ptr, fmt::format("required field '{}' is missing", name.get<std::string>()));
          }
        }
      } else if (key == "additionalProperties") {
        if (!doc.is_object()) continue;
        const json* props = schema.contains("properties") ? &schema.at("properties") : nullptr;
        for (const auto& [name, sub] : doc.items()) {
          if (props && props->contains(name)) continue;
          if (value.is_boolean() && !value.get<bool>())
            fail(ptr, fmt::format("unknown field '{}'", name));
          if (value.is_object()) check(sub, value, ptr + "/" + name);
        }
      } else if (key == "items") {
        if (!doc.is_array()) continue;
        for (std::size_t i = 0; i < doc.size(); ++i)
          check(doc[i], value, ptr + "/" + std::to_string(i));
      } else if (key == "minItems" || key == "maxItems") {
        if (!doc.is_array()) continue;
        const auto n = value.get<std::size_t>();
        if (key == "minItems" && doc.size() < n)
          fail(ptr, fmt::format("needs at least {} items, has {}", n, doc.size()));
        if (key == "maxItems" && doc.size() > n)
          fail(ptr, fmt::format("takes at most {} items, has {}", n, doc.size()));
      } else if (key == "minimum" || key == "maximum" || key == "exclusiveMinimum" ||
                 key == "exclusiveMaximum") {
        if (!doc.is_number()) continue;
        const double v = doc.get<double>(), b = value.get<double>();
        if (key == "minimum" && !(v >= b)) fail(ptr, fmt::format("must be >= {}, got {}", b, v));
        if (key == "maximum" && !(v <= b)) fail(ptr, fmt::format("must be <= {}, got {}", b, v));
        if (key == "exclusiveMinimum" && !(v > b))
          fail(ptr, fmt::format("must be > {}, got {}", b, v));
        if (key == "exclusiveMaximum" && !(v < b))
          fail(ptr, fmt::format("must be < {}, got {}", b, v));
      } else if (key == "minLength") {
        if (doc.is_string() && doc.get<std::string>().size() < value.get<std::size_t>()) {
          fail(ptr, fmt::format("must have at least {} characters", value.get<std::size_t>()));
        }
      } else if (key == "oneOf" || key == "anyOf") {
        int matches = 0;
        std::string first_error;
        for (const json& sub : value) {
          try {
            check(doc, sub, ptr);
            ++matches;
          } catch (const FormatError& e) {
            if (first_error.empty()) first_error = e.what();
          }
        }
        if (matches == 0) throw FormatError(first_error);
        if (key == "oneOf" && matches > 1) fail(ptr, "matches more than one of the allowed forms");
      } else if (key == "allOf") {
        for (const json& sub : value) check(doc, sub, ptr);
      } else if (key == "if" || key == "then" || key == "else") {
        if (key != "if") continue;
        bool ok = true;
        try {
          check(doc, value, ptr);
        } catch (const FormatError&) {
          ok = false;
        }
        if (ok && schema.contains("then")) check(doc, schema.at("then"), ptr);
        if (!ok && schema.contains("else")) check(doc, schema.at("else"), ptr);
      } else if (key == "title" || key == "description" || key == "default" || key == "$schema" ||
                 key == "$id" || key == "$comment" || key == "$defs" || key == "examples") {
        continue;
      } else {
        throw ConfigError(
            fmt::format("{}: schema keyword '{}' at {} is not supported", what_, key, ptr));
      }
    }
  }

 private:
  [[noreturn]] void fail(const std::string& ptr, const std::string& why) const {
    throw FormatError(fmt::format("{}: {}: {}", what_, ptr.empty() ? "/" : ptr, why));
  }

  static bool isType(const json& doc, const std::string& type) {
    if (type == "object") return doc.is_object();
    if (type == "array") return doc.is_array();
    if (type == "string") return doc.is_string();
    if (type == "boolean") return doc.is_boolean();
    if (type == "null") return doc.is_null();
    if (type == "number") return doc.is_number();
    if (type == "integer") {
      return doc.is_number_integer() ||
             (doc.is_number_float() && std::floor(doc.get<double>()) == doc.get<double>());
    }
    return false;
  }

  void checkType(const json& doc, const json& type, const std::string& ptr) const {
    if (type.is_string()) {
      if (!isType(doc, type.get<std::string>())) {
        fail(ptr, fmt::format("must be of type {}, got {}", type.get<std::string>(), brief(doc)));
      }
      return;
    }
    for (const json& t : type) {
      if (isType(doc, t.get<std::string>())) return;
    }
    fail(ptr, fmt::format("must be of type {}, got {}", type.dump(), brief(doc)));
  }

  const json& resolve(const std::string& ref) const {
    const std::string prefix = "#/$defs/";
    if (ref.rfind(prefix, 0) != 0 || !root_.contains("$defs") ||
        !root_["$defs"].contains(ref.substr(prefix.size()))) {
      throw ConfigError(fmt::format("{}: schema reference '{}' cannot be resolved", what_, ref));
    }
    return root_["$defs"][ref.substr(prefix.size())];
  }

  const json& root_;
  std::string what_;
};

}  // namespace

void validateJson(const json& document, const json& schema, const std::string& what) {
  Validator(schema, what).check(document, schema, "");
}

const json& embeddedSchema(const std::string& name) {
  static const std::map<std::string, json> schemas = [] {
    std::map<std::string, json> m;
    for (const auto& [file, text] : detail::embeddedSchemaTexts())
      m.emplace(file, json::parse(text));
    return m;
  }();
  auto it = schemas.find(name);
  if (it == schemas.end()) throw ConfigError(fmt::format("no schema named '{}' is built in", name));
  return it->second;
}

json readJsonFile(const std::string& path) {
  const std::string text = readWholeFile(path);
  json doc;
  try {
    bool too_deep = false;
    const json::parser_callback_t limit_depth = [&](int depth, json::parse_event_t, json&) {
      if (depth > kMaxJsonDepth) too_deep = true;
      return !too_deep;
    };
    doc = json::parse(text, limit_depth);
    if (too_deep)
      throw FormatError(fmt::format("{}: JSON nested deeper than {} levels", path, kMaxJsonDepth));
  } catch (const json::parse_error& e) {
    std::string msg = e.what();
    const auto colon = msg.find("parse error");
    throw FormatError(fmt::format("{}: malformed JSON: {}", path,
                                  colon == std::string::npos ? msg : msg.substr(colon)));
  } catch (const json::exception& e) {  // a number beyond double's range (1e309), ...
    std::string msg = e.what();
    const auto bracket = msg.find("] ");
    throw FormatError(fmt::format("{}: unreadable JSON: {}", path,
                                  bracket == std::string::npos ? msg : msg.substr(bracket + 2)));
  }
  return doc;
}

json readValidatedJson(const std::string& path, const std::string& schema_name) {
  json doc = readJsonFile(path);
  validateJson(doc, embeddedSchema(schema_name), path);
  return doc;
}

}  // namespace gprmap
