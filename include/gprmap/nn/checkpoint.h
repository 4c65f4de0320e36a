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

/// Writes the module's parameters and buffers to `path` atomically; throws IoError.
void saveModule(const torch::nn::Module& module, const std::filesystem::path& path);

/// Reads parameters and buffers saved by saveModule into a module of the same architecture;
/// throws IoError for a missing file and FormatError for a file that is not such a checkpoint or
/// belongs to another architecture.
void loadModule(torch::nn::Module& module, const std::filesystem::path& path);

/// The integer value of the one-element buffer `name` of a checkpoint (for example the variant of
/// an architecture, read before the module is built); throws like loadModule, and FormatError
/// naming the file when it has no such buffer.
std::int64_t readIntegerBuffer(const std::filesystem::path& path, const std::string& name);

}  // namespace gprmap::nn
