#pragma once
/// \file
/// Atomic file writes: write to a temporary file beside the target, fsync it, then rename it over
/// the target. A reader never sees a half-written file, and a failed write leaves nothing behind.

#include <filesystem>
#include <string>

namespace gprmap {

/// Owns the temporary path of one pending write. Write the content to `tempPath()` (with any
/// library), then call `commit()`. If commit() is never reached (an exception), the destructor
/// removes the temporary file. Not copyable.
class AtomicFile {
 public:
  /// Throws IoError if the target's folder does not exist.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& tempPath() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  /// fsyncs the temporary file, renames it onto the target and fsyncs the folder; throws IoError
  /// when the file is not in place (a folder that cannot be synced after the rename only warns).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

/// Throws IoError("<target>: folder '<folder>' does not exist") unless the folder that will hold
/// `target` exists, and IoError if `target` is a folder; lets long jobs fail before the work
/// rather than after it.
void requireOutputFolder(const std::filesystem::path& target);

/// Throws IoError naming `folder` unless it is a folder or could be made: the nearest part of it
/// that exists must be a writable folder (checked before work that cannot be undone, such as a
/// store's commit, whose report folder is made after it).
void requireCreatableFolder(const std::filesystem::path& folder);

/// Writes `content` to `target` atomically; throws IoError naming the file.
void writeFileAtomically(const std::filesystem::path& target, const std::string& content);

}  // namespace gprmap
