#include "byte_reader.h"

#include <fstream>
#include <iterator>

#include "gprmap/core/input_file.h"

namespace gprmap::io::detail {

std::vector<std::uint8_t> readFileBytes(const std::filesystem::path& path) {
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw IoError(fmt::format("{}: {}", path.string(),
                              std::filesystem::exists(path) ? "cannot read file" : "no such file"));
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) {
    throw IoError(fmt::format("{}: read failed", path.string()));
  }
  return bytes;
}

std::string readTextFile(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes = readFileBytes(path);
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace gprmap::io::detail
