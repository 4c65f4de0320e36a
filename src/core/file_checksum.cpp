#include "gprmap/core/file_checksum.h"

#include <fmt/format.h>
#include <zlib.h>

#include <fstream>
#include <vector>

#include "gprmap/core/error.h"

namespace gprmap {

std::string fileChecksum(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("{}: cannot open", path.string()));
  uLong crc = crc32(0L, Z_NULL, 0);
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize n = in.gcount();
    if (n > 0)
      crc = crc32(crc, reinterpret_cast<const Bytef*>(buffer.data()), static_cast<uInt>(n));
  }
  return fmt::format("crc32:{:08x}", static_cast<unsigned>(crc));
}

}  // namespace gprmap
