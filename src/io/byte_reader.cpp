#include "byte_reader.h"

#include <fstream>

#include "gprmap/core/input_file.h"

namespace gprmap::io::detail {

std::vector<std::uint8_t> readFileBytes(const std::filesystem::path& path) {
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("{}: cannot read file", path.string()));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) {
    throw IoError(fmt::format("{}: read failed", path.string()));
  }
  return bytes;
}

}  // namespace gprmap::io::detail
