#include "gprmap/nn/checkpoint.h"

#include <fmt/format.h>
#include <torch/serialize.h>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"

namespace gprmap::nn {

void saveModule(const torch::nn::Module& module, const std::filesystem::path& path) {
  AtomicFile file(path);
  try {
    torch::serialize::OutputArchive archive;
    module.save(archive);
    archive.save_to(file.tempPath().string());
  } catch (const c10::Error& e) {
    throw IoError(
        fmt::format("{}: cannot write the network: {}", path.string(), e.what_without_backtrace()));
  }
  file.commit();
}

void loadModule(torch::nn::Module& module, const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError(fmt::format("{}: no such weights file", path.string()));
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path.string());
    module.load(archive);
  } catch (const c10::Error& e) {
    std::string what = e.what_without_backtrace();
    if (const auto nl = what.find('\n'); nl != std::string::npos) what.resize(nl);
    throw FormatError(
        fmt::format("{}: not weights of the {} network: {}", path.string(), module.name(), what));
  }
}

}  // namespace gprmap::nn
