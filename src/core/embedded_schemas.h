#pragma once
// The JSON Schemas of schemas/, compiled into the library (generated embedded_schemas.cpp).

#include <string>
#include <utility>
#include <vector>

namespace gprmap::detail {

/// (file name, schema text) for every schemas/*.json at build time.
const std::vector<std::pair<std::string, std::string>>& embeddedSchemaTexts();

}  // namespace gprmap::detail
