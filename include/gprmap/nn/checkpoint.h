#pragma once
/// \file
/// Saving and loading a network's parameters and buffers (libtorch's archive format), with
/// gprmap's conventions: atomic writes, and one-line errors naming the file. Include only from
/// translation units that already use libtorch.

#include <torch/nn/module.h>

#include <cstdint>
#include <filesystem>
#include <string>

namespace gprmap::nn {

/// How saveModule stores floating-point parameters.
enum class WeightStorage {
  kFloat32,  ///< as they are (libtorch's nested archive of the module)
  /// Weight matrices (2 or more dimensions, at least kMinQuantizedElements values) as int8, one
  /// symmetric scale per output row (max |w| / 127); biases, norms and buffers as float32. A
  /// quarter of the size; each weight within half a step (scale / 2) of its float value.
  kInt8Rows,
};
inline constexpr std::int64_t kMinQuantizedElements = 1024;

/// Writes the module's parameters and buffers to `path` atomically; throws IoError.
void saveModule(const torch::nn::Module& module, const std::filesystem::path& path,
                WeightStorage storage = WeightStorage::kFloat32);

/// Reads parameters and buffers saved by saveModule (either storage) into a module of the same
/// architecture; throws IoError for a missing file and FormatError for a file that is not such a
/// checkpoint or belongs to another architecture.
void loadModule(torch::nn::Module& module, const std::filesystem::path& path);

/// The integer value of the one-element buffer `name` of a checkpoint (for example the variant of
/// an architecture, read before the module is built); throws like loadModule, and FormatError
/// naming the file when it has no such buffer.
std::int64_t readIntegerBuffer(const std::filesystem::path& path, const std::string& name);

}  // namespace gprmap::nn
