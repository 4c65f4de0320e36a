#include "gprmap/core/input_file.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <system_error>

#include "gprmap/core/error.h"

namespace gprmap {

namespace fs = std::filesystem;

void requireRegularFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found)
    throw IoError(fmt::format("{}: no such file", path.string()));
  if (ec) throw IoError(fmt::format("{}: cannot be read: {}", path.string(), ec.message()));
  if (status.type() == fs::file_type::directory)
    throw IoError(fmt::format("{}: is a folder, not a file", path.string()));
  if (status.type() != fs::file_type::regular)
    throw IoError(
        fmt::format("{}: is not a regular file (a pipe, device or socket)", path.string()));
}

std::string readWholeFile(const fs::path& path) {
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("{}: cannot be opened for reading", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(fmt::format("{}: read failed", path.string()));
  return text.str();
}

}  // namespace gprmap
