#pragma once
/// \file
/// The rule for file outputs that replace a file already there (README, "outputs").

#include <filesystem>
#include <functional>
#include <string>

namespace gprmap {

/// requireOutputFolder (atomic_file.h), and an existing `target` is replaced only if it is empty or
/// an earlier output of the same kind (`isSameKind` of its first 256 bytes): a file export given a
/// store's tileset.json, or a survey's manifest.json, would otherwise overwrite it. IoError naming
/// `target` and `kind` ("GeoJSON") otherwise.
void requireReplaceableFile(const std::filesystem::path& target, const char* kind,
                            const std::function<bool(const std::string& head)>& isSameKind);

}  // namespace gprmap
