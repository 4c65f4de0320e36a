#pragma once
/// \file
/// A folder of one job's own under the system's temporary folder (mkdtemp: a unique name, so
/// that two jobs never share one), removed with all it holds when the owner goes out of scope,
/// on success, error or interruption.

#include <filesystem>
#include <optional>
#include <string>

namespace gprmap {

class TemporaryFolder {
 public:
  /// Creates `<tmp>/<prefix>XXXXXX`; IoError if it cannot.
  explicit TemporaryFolder(const std::string& prefix);
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The folder a job works in: the one the user gave (`--work`: kept, to look at or reuse), or,
/// where none is given (empty), a TemporaryFolder of its own.
class WorkFolder {
 public:
  WorkFolder(const std::filesystem::path& given, const std::string& temporary_prefix);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::optional<TemporaryFolder> temporary_;
  std::filesystem::path path_;
};

}  // namespace gprmap
