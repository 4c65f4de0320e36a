#pragma once
// The two halves of readGprMaxOutput (gprmap/io/gprmax_output.h). Private to io.

#include <filesystem>

#include "gprmap/io/gprmax_output.h"

namespace gprmap::io::detail {

/// Reads the file with libhdf5 in this process; IoError or FormatError naming it.
GprMaxOutput readGprMaxInProcess(const std::filesystem::path& path);
/// Runs readGprMaxInProcess in a forked child, with a deadline no sound file comes near (10 s plus
/// 1 s per 10 MB), and returns its result or rethrows its error; a crash or a timeout of the child
/// is a FormatError calling the file corrupted.
GprMaxOutput readGprMaxInChildProcess(const std::filesystem::path& path);

}  // namespace gprmap::io::detail
