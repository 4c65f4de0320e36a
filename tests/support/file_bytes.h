#pragma once
// A whole file's bytes, for tests that read our binary outputs back by their specification.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace gprmap::testing {

inline std::string fileBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace gprmap::testing
