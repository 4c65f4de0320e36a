#pragma once
/// \file
/// Opening an input file: every reader checks first that the path is a regular file, so that a
/// folder, a named pipe (which would block the read for good) or a device given by mistake is a
/// one-line IoError naming it, not a hang or a stream error.

#include <filesystem>
#include <string>

namespace gprmap {

/// Throws IoError naming `path` unless it is a regular file (links followed): "no such file",
/// "is a folder, not a file", "is not a regular file (a pipe, device or socket)", or the system's
/// reason where its status cannot be read (a loop of links, a permission).
void requireRegularFile(const std::filesystem::path& path);

/// The whole file, after requireRegularFile; IoError naming it if it cannot be read.
std::string readWholeFile(const std::filesystem::path& path);

}  // namespace gprmap
