#pragma once
/// \file
/// A file's checksum, for manifests that must notice a changed or corrupted file and for naming
/// which weights made a descriptor.

#include <filesystem>
#include <string>

namespace gprmap {

/// "crc32:xxxxxxxx" of a file's bytes (zlib's CRC-32); throws IoError naming the file.
std::string fileChecksum(const std::filesystem::path& path);

}  // namespace gprmap
