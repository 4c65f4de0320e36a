#pragma once
// File-level helpers of the store: the writer's lock and file checksums. Private to tiles.

#include <filesystem>
#include <string>

namespace gprmap::tiles::detail {

/// An exclusive advisory lock (flock) on STORE/.lock, released when destroyed (or when the process
/// dies, so a killed writer never leaves a stale lock). Throws StoreLockedError if another
/// process holds it.
class StoreLock {
 public:
  explicit StoreLock(const std::filesystem::path& store);
  ~StoreLock();
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace gprmap::tiles::detail
