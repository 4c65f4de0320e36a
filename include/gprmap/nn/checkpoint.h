#pragma once
/// \file
/// Saving and loading a network's parameters and buffers (libtorch's archive format), with
/// gprmap's conventions: atomic writes, and one-line errors naming the file. Include only from
/// translation units that already use libtorch.

#include <torch/nn/module.h>

#include <filesystem>

namespace gprmap::nn {

/// Writes the module's parameters and buffers to `path` atomically; throws IoError.
void saveModule(const torch::nn::Module& module, const std::filesystem::path& path);

/// Reads parameters and buffers saved by saveModule into a module of the same architecture;
/// throws IoError for a missing file and FormatError for a file that is not such a checkpoint or
/// belongs to another architecture.
void loadModule(torch::nn::Module& module, const std::filesystem::path& path);

}  // namespace gprmap::nn
