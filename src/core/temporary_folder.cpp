#include "gprmap/core/temporary_folder.h"

#include <fmt/format.h>
#include <stdlib.h>

#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"

namespace gprmap {
namespace fs = std::filesystem;

TemporaryFolder::TemporaryFolder(const std::string& prefix) {
  std::error_code ec;
  const fs::path base = fs::temp_directory_path(ec);
  if (ec) throw IoError(fmt::format("no temporary folder: {}", ec.message()));
  std::string pattern = (base / (prefix + "XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw IoError(fmt::format("{}: cannot create a temporary folder", pattern));
  path_ = pattern;
  registerForRemovalOnInterrupt(path_);
}

TemporaryFolder::~TemporaryFolder() {
  unregisterForRemovalOnInterrupt(path_);
  std::error_code ec;
  fs::remove_all(path_, ec);
}

WorkFolder::WorkFolder(const fs::path& given, const std::string& temporary_prefix) {
  if (given.empty()) temporary_.emplace(temporary_prefix);
  path_ = temporary_ ? temporary_->path() : given;
}

}  // namespace gprmap
