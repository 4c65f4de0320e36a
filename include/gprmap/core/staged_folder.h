#pragma once
/// \file
/// Folder outputs written as a whole (a simulated survey, a data set, an export, a new store):
/// the work goes into a hidden staging folder beside the target, and only `commit()` puts it in
/// the target's place. A failed or interrupted job removes its staging folder and leaves the
/// target as it was, so a reader never meets half a survey or half an export.

#include <filesystem>
#include <functional>
#include <string>

namespace gprmap {

class StagedFolder {
 public:
  /// Stages `target` (its parent folders are created; "out/", "out/." name the same folder, a
  /// link is followed). `marker`, if not empty, is the file that marks an earlier output of the
  /// same kind ("manifest.json"): an existing target is replaced only if it is empty or holds
  /// that file; any other existing target (a file, or a folder holding something else) is
  /// refused with an IoError, here before any work and again at commit (another job may have
  /// written there meanwhile). A target that is a mount point is staged inside itself.
  StagedFolder(std::filesystem::path target, std::string marker);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where to write the folder's content until commit().
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  /// Moves the staged folder onto the target (an earlier output there is removed); IoError on
  /// failure, the target then left as it was.
  void commit();
  /// Runs `work(path())`, then commit(): the folder appears whole, or not at all. An error the
  /// work raises names the target where it named the staging folder (its kind kept), so that a
  /// message points at the folder the user asked for.
  void write(const std::function<void(const std::filesystem::path&)>& work);

 private:
  /// IoError unless the target is absent, empty, or an earlier output (holds the marker).
  void requireReplaceable() const;

  std::filesystem::path target_;
  std::string marker_;
  std::filesystem::path staging_;
  bool in_place_ = false;  ///< the target is a mount point: staged inside it
  bool committed_ = false;
};

}  // namespace gprmap
