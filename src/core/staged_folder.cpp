#include "gprmap/core/staged_folder.h"

#include <fmt/format.h>
#include <sys/stat.h>

#include <random>

#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"

namespace gprmap {
namespace fs = std::filesystem;
namespace {

std::string randomSuffix() {
  std::random_device rd;
  return fmt::format("{:08x}", rd());
}

/// The absolute, normalized folder `target` names: "out/", "out/." and "x/../out" all name
/// /cwd/out; a symbolic link is followed to the folder it names. IoError for the root or none.
fs::path resolveTarget(const fs::path& target) {
  fs::path p = fs::absolute(target).lexically_normal();
  while (!p.has_filename() && p != p.root_path()) p = p.parent_path();
  if (p == p.root_path() || target.empty())
    throw IoError(fmt::format("'{}': give a new folder's name to write", target.string()));
  std::error_code ec;
  if (fs::is_symlink(p, ec)) {
    const fs::path real = fs::canonical(p, ec);
    if (ec) throw IoError(fmt::format("{}: a link to nowhere: {}", p.string(), ec.message()));
    return resolveTarget(real);
  }
  return p;
}

/// `message` with every mention of `staging` replaced by `target`.
std::string naming(std::string message, const std::string& staging, const std::string& target) {
  for (auto at = message.find(staging); at != std::string::npos;
       at = message.find(staging, at + target.size()))
    message.replace(at, staging.size(), target);
  return message;
}

/// Inside a catch block: raises the error being handled again, of its kind (the known ones),
/// with every mention of `staging` replaced by `target`.
[[noreturn]] void rethrowNamingTarget(const std::string& staging, const std::string& target) {
  try {
    throw;
  } catch (const IoError& e) {
    throw IoError(naming(e.what(), staging, target));
  } catch (const FormatError& e) {
    throw FormatError(naming(e.what(), staging, target));
  } catch (const ConfigError& e) {
    throw ConfigError(naming(e.what(), staging, target));
  } catch (const Error& e) {
    throw Error(naming(e.what(), staging, target));
  }
}

/// Whether `folder` lies on another file system than its parent (a mount point), where a
/// rename from beside it cannot reach.
bool isMountPoint(const fs::path& folder) {
  struct stat own {
  }, parent{};
  return ::stat(folder.c_str(), &own) == 0 && ::stat(folder.parent_path().c_str(), &parent) == 0 &&
         own.st_dev != parent.st_dev;
}

}  // namespace

StagedFolder::StagedFolder(fs::path target, std::string marker)
    : target_(resolveTarget(target)), marker_(std::move(marker)) {
  requireReplaceable();
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec) {
    throw IoError(fmt::format("{}: cannot create folder '{}': {}", target_.string(),
                              target_.parent_path().string(), ec.message()));
  }
  in_place_ = fs::is_directory(target_, ec) && isMountPoint(target_);
  const std::string name =
      fmt::format(".{}.partial-{}", target_.filename().string(), randomSuffix());
  staging_ = in_place_ ? target_ / name : target_.parent_path() / name;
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

void StagedFolder::requireReplaceable() const {
  std::error_code ec;
  if (!fs::exists(target_, ec)) return;
  if (!fs::is_directory(target_, ec))
    throw IoError(fmt::format("{}: exists and is not a folder", target_.string()));
  for (const auto& entry : fs::directory_iterator(target_, ec)) {
    if (entry.path() == staging_) continue;
    if (!marker_.empty() && fs::exists(target_ / marker_, ec)) return;  // an earlier output
    throw IoError(
        fmt::format("{}: folder exists and holds other files ({}, ...){}; give a new folder",
                    target_.string(), entry.path().filename().string(),
                    marker_.empty() ? "" : fmt::format(", no {} of an earlier output", marker_)));
  }
}

void StagedFolder::commit() {
  // Checked again: another job may have written there meanwhile (two runs making one store).
  requireReplaceable();
  std::error_code ec;
  if (in_place_) {  // a mount point: the finished entries move in, the earlier ones go
    for (const auto& entry : fs::directory_iterator(target_, ec))
      if (entry.path() != staging_) fs::remove_all(entry.path(), ec);
    for (const auto& entry : fs::directory_iterator(staging_, ec)) {
      fs::rename(entry.path(), target_ / entry.path().filename(), ec);
      if (ec) {
        throw IoError(fmt::format("{}: cannot move {} into place: {}", target_.string(),
                                  entry.path().filename().string(), ec.message()));
      }
    }
    fs::remove(staging_, ec);
    committed_ = true;
    return;
  }
  fs::path previous;
  if (fs::exists(target_, ec)) {
    previous = target_.parent_path() /
               fmt::format(".{}.previous-{}", target_.filename().string(), randomSuffix());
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

void StagedFolder::write(const std::function<void(const fs::path&)>& work) {
  const std::string staging = staging_.string(), target = target_.string();
  try {
    work(staging_);
  } catch (const CancelledError&) {
    throw;
  } catch (const Error& e) {
    // An error that does not name the staging folder goes on as it is (its own kind, a
    // StoreLockedError say); one that does is raised again naming the target.
    if (std::string(e.what()).find(staging) == std::string::npos) throw;
    rethrowNamingTarget(staging, target);
  }
  commit();
}

}  // namespace gprmap
