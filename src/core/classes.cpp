#include "gprmap/core/classes.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"

namespace gprmap {

const std::vector<ClassInfo>& classList() {
  static const std::vector<ClassInfo> list = [] {
    const nlohmann::json& doc = embeddedSchema("classes.json");
    validateJson(doc, embeddedSchema("classes.schema.json"), "schemas/classes.json");
    std::vector<ClassInfo> out;
    for (const auto& c : doc.at("classes"))
      out.push_back({c.at("id"), c.at("name"), c.at("description")});
    std::sort(out.begin(), out.end(),
              [](const ClassInfo& a, const ClassInfo& b) { return a.id < b.id; });
    return out;
  }();
  return list;
}

int classId(std::string_view name) {
  std::string known;
  for (const ClassInfo& c : classList()) {
    if (c.name == name) return c.id;
    known += (known.empty() ? "" : ", ") + c.name;
  }
  throw ConfigError(fmt::format("unknown class '{}' (known: {})", name, known));
}

const std::string& className(int id) {
  for (const ClassInfo& c : classList()) {
    if (c.id == id) return c.name;
  }
  throw ConfigError(fmt::format("unknown class id {}", id));
}

}  // namespace gprmap
