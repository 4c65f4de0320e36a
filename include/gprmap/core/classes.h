#pragma once
/// \file
/// The class labels every module shares (soil, pipe, cable, stone, board, void), from the one
/// list in `schemas/classes.json` (embedded at build time and validated against
/// `schemas/classes.schema.json`). Ids are stable and fit in a byte.

#include <string>
#include <string_view>
#include <vector>

namespace gprmap {

struct ClassInfo {
  int id = 0;
  std::string name;
  std::string description;
};

/// All classes, in id order.
const std::vector<ClassInfo>& classList();
/// Id of the class named `name`; throws ConfigError listing the known names otherwise.
int classId(std::string_view name);
/// Name of class `id`; throws ConfigError for an unknown id.
const std::string& className(int id);

}  // namespace gprmap
