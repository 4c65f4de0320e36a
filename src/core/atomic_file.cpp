#include "gprmap/core/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>

#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/logging.h"

namespace gprmap {
namespace fs = std::filesystem;
namespace {

void fsyncPath(const fs::path& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) {
    throw IoError(
        fmt::format("{}: cannot open for fsync: {}", path.string(), std::strerror(errno)));
  }
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) {
    throw IoError(fmt::format("{}: fsync failed: {}", path.string(), std::strerror(errno)));
  }
}

}  // namespace

void requireOutputFolder(const fs::path& target) {
  fs::path folder = target.parent_path();
  if (folder.empty()) folder = ".";
  if (!fs::is_directory(folder)) {
    throw IoError(fmt::format("{}: folder '{}' {}", target.string(), folder.string(),
                              fs::exists(folder) ? "is not a folder" : "does not exist"));
  }
  if (fs::is_directory(target))
    throw IoError(fmt::format("{}: is a folder, not a file", target.string()));
}

void requireCreatableFolder(const fs::path& folder) {
  fs::path existing = fs::absolute(folder).lexically_normal();
  while (!existing.empty() && !fs::exists(existing) && existing != existing.root_path())
    existing = existing.parent_path();
  if (!fs::is_directory(existing)) {
    throw IoError(fmt::format("{}: cannot create folder: '{}' is not a folder", folder.string(),
                              existing.string()));
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    throw IoError(fmt::format("{}: cannot create folder: '{}' is not writable", folder.string(),
                              existing.string()));
  }
}

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  requireOutputFolder(target_);
  const fs::path folder = target_.parent_path().empty() ? fs::path(".") : target_.parent_path();
  std::random_device rd;
  temp_ = folder / fmt::format(".{}.tmp-{:08x}", target_.filename().string(), rd());
  registerForRemovalOnInterrupt(temp_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
    unregisterForRemovalOnInterrupt(temp_);
  }
}

void AtomicFile::commit() {
  fsyncPath(temp_, false);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) {
    throw IoError(fmt::format("{}: cannot move finished file into place: {}", target_.string(),
                              ec.message()));
  }
  committed_ = true;
  unregisterForRemovalOnInterrupt(temp_);
  // The file is in place: a folder that cannot be synced is no failure to undo (a caller rolling
  // back would delete what the new file names), only a rename that may not survive a power loss.
  const fs::path folder = target_.parent_path().empty() ? fs::path(".") : target_.parent_path();
  try {
    fsyncPath(folder, true);
  } catch (const IoError& e) {
    log::warn("{} (written; the rename may not survive a power loss)", e.what());
  }
}

void writeFileAtomically(const fs::path& target, const std::string& content) {
  AtomicFile file(target);
  {
    errno = 0;
    std::ofstream out(file.tempPath(), std::ios::binary);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      throw IoError(fmt::format("{}: write failed{}", target.string(),
                                errno ? fmt::format(": {}", std::strerror(errno)) : ""));
    }
  }
  file.commit();
}

}  // namespace gprmap
