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

namespace {

// A flat archive (WeightStorage::kInt8Rows) marks itself with this buffer; its keys are the
// module's dotted names with '.' written as kSeparator, a quantized tensor's int8 values under
// key + kQuantized and its row scales under key + kScale.
constexpr const char* kFlatMarker = "gprmap_flat_weights";
constexpr const char* kSeparator = "__";
constexpr const char* kQuantized = "__int8";
constexpr const char* kScale = "__scale";

std::string flatKey(std::string name) {
  for (std::size_t at = name.find('.'); at != std::string::npos; at = name.find('.', at))
    name.replace(at, 1, kSeparator);
  return name;
}

void requireShape(const std::filesystem::path& path, const torch::nn::Module& module,
                  const std::string& name, const std::vector<std::int64_t>& got,
                  const std::vector<std::int64_t>& expected) {
  if (got != expected)
    throw FormatError(fmt::format(
        "{}: not weights of this {} network: '{}' has shape [{}], expected [{}]", path.string(),
        module.name(), name, fmt::join(got, ", "), fmt::join(expected, ", ")));
}

bool quantizable(const torch::Tensor& t) {
  return t.is_floating_point() && t.dim() >= 2 && t.numel() >= kMinQuantizedElements;
}

void writeFlat(const torch::nn::Module& module, torch::serialize::OutputArchive& archive) {
  torch::NoGradGuard no_grad;
  archive.write(kFlatMarker, torch::ones({1}, torch::kInt64), /*is_buffer=*/true);
  for (const auto& item : module.named_parameters()) {
    const torch::Tensor w = item.value().detach().to(torch::kFloat32);
    const std::string key = flatKey(item.key());
    if (!quantizable(w)) {
      archive.write(key, w, /*is_buffer=*/true);
      continue;
    }
    const torch::Tensor rows = w.reshape({w.size(0), -1});
    const torch::Tensor scale = (std::get<0>(rows.abs().max(1)) / 127.0).clamp_min(1e-30);
    const torch::Tensor q = torch::round(rows / scale.unsqueeze(1)).clamp(-127, 127);
    archive.write(key + kQuantized, q.to(torch::kInt8).reshape(w.sizes()), /*is_buffer=*/true);
    archive.write(key + kScale, scale, /*is_buffer=*/true);
  }
  for (const auto& item : module.named_buffers())
    archive.write(flatKey(item.key()), item.value(), /*is_buffer=*/true);
}

/// Reads a flat archive into the module, every tensor checked against its shape there.
void readFlat(torch::nn::Module& module, torch::serialize::InputArchive& archive,
              const std::filesystem::path& path) {
  torch::NoGradGuard no_grad;
  const auto missing = [&](const std::string& name) {
    return FormatError(fmt::format("{}: not weights of the {} network: no '{}' in the file",
                                   path.string(), module.name(), name));
  };
  const auto assign = [&](const std::string& name, torch::Tensor& target,
                          const torch::Tensor& value) {
    requireShape(path, module, name, value.sizes().vec(), target.sizes().vec());
    target.copy_(value);
  };
  for (auto& item : module.named_parameters()) {
    const std::string key = flatKey(item.key());
    torch::Tensor value, scale;
    if (archive.try_read(key + kQuantized, value, true)) {
      if (!archive.try_read(key + kScale, scale, true) || value.dim() < 1 ||
          scale.numel() != value.size(0))
        throw missing(item.key() + " (its row scales)");
      value = (value.to(torch::kFloat32).reshape({value.size(0), -1}) * scale.unsqueeze(1))
                  .reshape(value.sizes());
    } else if (!archive.try_read(key, value, true)) {
      throw missing(item.key());
    }
    assign(item.key(), item.value(), value);
  }
  for (auto& item : module.named_buffers()) {
    torch::Tensor value;
    if (!archive.try_read(flatKey(item.key()), value, true)) throw missing(item.key());
    assign(item.key(), item.value(), value);
  }
}

/// FormatError at the first parameter or buffer holding NaN or infinity (a training that
/// diverged writes such weights; a network run on them answers nonsense without a sign).
void requireFiniteWeights(const torch::nn::Module& module, const std::filesystem::path& path,
                          bool saving = false) {
  const auto check = [&](const std::string& name, const torch::Tensor& t) {
    if (!t.is_floating_point() || torch::isfinite(t).all().item<bool>()) return;
    if (saving) {
      throw ConfigError(fmt::format(
          "{}: not written: weight '{}' of the {} network holds NaN or infinity (the training "
          "diverged; a lower --lr?)",
          path.string(), name, module.name()));
    }
    throw FormatError(fmt::format("{}: weight '{}' of the {} network holds NaN or infinity",
                                  path.string(), name, module.name()));
  };
  for (const auto& item : module.named_parameters()) check(item.key(), item.value());
  for (const auto& item : module.named_buffers()) check(item.key(), item.value());
}

}  // namespace

void saveModule(const torch::nn::Module& module, const std::filesystem::path& path,
                WeightStorage storage) {
  requireFiniteWeights(module, path, /*saving=*/true);
  AtomicFile file(path);
  try {
    torch::serialize::OutputArchive archive;
    if (storage == WeightStorage::kInt8Rows)
      writeFlat(module, archive);
    else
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
    torch::Tensor marker;
    if (archive.try_read(kFlatMarker, marker, /*is_buffer=*/true)) {
      readFlat(module, archive, path);
      requireFiniteWeights(module, path);
      return;
    }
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
  for (const auto& [name, sizes] : expected) requireShape(path, module, name, loaded[name], sizes);
  requireFiniteWeights(module, path);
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
