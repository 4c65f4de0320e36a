#include "gprmap/core/staged_folder.h"

#include <fmt/format.h>

#include <random>

#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"

namespace gprmap {
namespace fs = std::filesystem;
namespace {

fs::path besideTarget(const fs::path& target, const char* what) {
  std::random_device rd;
  return target.parent_path() /
         fmt::format(".{}.{}-{:08x}", target.filename().string(), what, rd());
}

}  // namespace

StagedFolder::StagedFolder(fs::path target, const std::string& marker) {
  while (!target.empty() && !target.has_filename()) target = target.parent_path();  // "dir/"
  if (target.empty() || target == "." || target == "..")
    throw IoError(fmt::format("'{}': give a new folder's name to write", target.string()));
  target_ = fs::absolute(target).lexically_normal();
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    if (!fs::is_directory(target_, ec))
      throw IoError(fmt::format("{}: exists and is not a folder", target_.string()));
    const bool empty = fs::is_empty(target_, ec);
    if (!empty && (marker.empty() || !fs::exists(target_ / marker, ec))) {
      throw IoError(fmt::format(
          "{}: folder exists and holds other files{}; give a new folder", target_.string(),
          marker.empty() ? "" : fmt::format(" (no {} of an earlier output)", marker)));
    }
  }
  fs::create_directories(target_.parent_path(), ec);
  if (ec) {
    throw IoError(fmt::format("{}: cannot create folder '{}': {}", target_.string(),
                              target_.parent_path().string(), ec.message()));
  }
  staging_ = besideTarget(target_, "partial");
  fs::create_directory(staging_, ec);
  if (ec) {
    throw IoError(
        fmt::format("{}: cannot create a staging folder: {}", target_.string(), ec.message()));
  }
  registerForRemovalOnInterrupt(staging_);
}

StagedFolder::~StagedFolder() {
  unregisterForRemovalOnInterrupt(staging_);
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedFolder::commit() {
  std::error_code ec;
  fs::path previous;
  if (fs::exists(target_, ec)) {
    previous = besideTarget(target_, "previous");
    fs::rename(target_, previous, ec);
    if (ec) {
      throw IoError(fmt::format("{}: cannot move the earlier output aside: {}", target_.string(),
                                ec.message()));
    }
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code restore;
    if (!previous.empty()) fs::rename(previous, target_, restore);
    throw IoError(fmt::format("{}: cannot move the finished folder into place: {}",
                              target_.string(), ec.message()));
  }
  committed_ = true;
  if (!previous.empty()) fs::remove_all(previous, ec);
}

}  // namespace gprmap
