#pragma once
/// \file
/// A file's checksum, for manifests that must notice a changed or corrupted file and for naming
/// which weights made a descriptor; a data set's fingerprint, for noticing one fused twice.

#include <filesystem>
#include <string>
#include <vector>

namespace gprmap {

/// "crc32:xxxxxxxx" of a file's bytes (zlib's CRC-32); throws IoError naming the file.
std::string fileChecksum(const std::filesystem::path& path);

/// "crc32:xxxxxxxx/N": zlib's CRC-32 of the files' bytes read one after another, and N, their total
/// size in bytes: a fingerprint of a data set (which files, in which order, with what in them).
/// Throws IoError naming the file.
std::string filesFingerprint(const std::vector<std::filesystem::path>& paths);

}  // namespace gprmap
