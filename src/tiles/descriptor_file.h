#pragma once
// A tile's descriptor records (tiles/README.md, "Descriptor files"). Private to tiles.

#include <filesystem>
#include <vector>

#include "gprmap/tiles/tile_store.h"

namespace gprmap::tiles::detail {

/// Writes the records atomically; positions are stored as float32 offsets from `origin_P`.
void writeDescriptorFile(const std::vector<DescriptorRecord>& records,
                         const Eigen::Vector3d& origin_P, const std::filesystem::path& path);
/// Throws FormatError naming the file (bad magic, version, truncated).
std::vector<DescriptorRecord> readDescriptorFile(const std::filesystem::path& path,
                                                 const Eigen::Vector3d& origin_P);

}  // namespace gprmap::tiles::detail
