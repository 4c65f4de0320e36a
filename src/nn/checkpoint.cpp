#include "gprmap/nn/checkpoint.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <torch/serialize.h>

#include <map>
#include <string>
#include <vector>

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
  // load() copies tensors by name without comparing shapes: a file of another architecture would
  // load and fail later, inside the network. Compare them here.
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> expected;
  for (const auto& item : module.named_parameters())
    expected.emplace_back(item.key(), item.value().sizes().vec());
  for (const auto& item : module.named_buffers())
    expected.emplace_back(item.key(), item.value().sizes().vec());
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
  std::map<std::string, std::vector<std::int64_t>> loaded;
  for (const auto& item : module.named_parameters())
    loaded[item.key()] = item.value().sizes().vec();
  for (const auto& item : module.named_buffers()) loaded[item.key()] = item.value().sizes().vec();
  for (const auto& [name, sizes] : expected) {
    if (loaded[name] != sizes)
      throw FormatError(fmt::format(
          "{}: not weights of this {} network: '{}' has shape [{}], expected [{}]", path.string(),
          module.name(), name, fmt::join(loaded[name], ", "), fmt::join(sizes, ", ")));
  }
}

std::int64_t readIntegerBuffer(const std::filesystem::path& path, const std::string& name) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError(fmt::format("{}: no such weights file", path.string()));
  torch::Tensor value;
  bool found = false;
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path.string());
    found = archive.try_read(name, value, /*is_buffer=*/true);
  } catch (const c10::Error& e) {
    std::string what = e.what_without_backtrace();
    if (const auto nl = what.find('\n'); nl != std::string::npos) what.resize(nl);
    throw FormatError(fmt::format("{}: not a weights file: {}", path.string(), what));
  }
  if (!found || value.numel() != 1 || value.is_floating_point())
    throw FormatError(
        fmt::format("{}: no integer buffer '{}' in these weights", path.string(), name));
  return value.item<std::int64_t>();
}

}  // namespace gprmap::nn
