#include "gprmap/core/file_checksum.h"

#include <fmt/format.h>
#include <zlib.h>

#include <cstdint>
#include <fstream>
#include <vector>

#include "gprmap/core/error.h"

namespace gprmap {

namespace {

/// `crc` carried on over the file's bytes; `bytes` counts them.
uLong addFile(uLong crc, const std::filesystem::path& path, std::uintmax_t& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("{}: cannot open", path.string()));
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize n = in.gcount();
    if (n > 0) {
      crc = crc32(crc, reinterpret_cast<const Bytef*>(buffer.data()), static_cast<uInt>(n));
      bytes += static_cast<std::uintmax_t>(n);
    }
  }
  if (in.bad()) throw IoError(fmt::format("{}: read failed", path.string()));
  return crc;
}

}  // namespace

std::string fileChecksum(const std::filesystem::path& path) {
  std::uintmax_t bytes = 0;
  const uLong crc = addFile(crc32(0L, Z_NULL, 0), path, bytes);
  return fmt::format("crc32:{:08x}", static_cast<unsigned>(crc));
}

std::string filesFingerprint(const std::vector<std::filesystem::path>& paths) {
  std::uintmax_t bytes = 0;
  uLong crc = crc32(0L, Z_NULL, 0);
  for (const auto& path : paths) crc = addFile(crc, path, bytes);
  return fmt::format("crc32:{:08x}/{}", static_cast<unsigned>(crc), bytes);
}

}  // namespace gprmap
