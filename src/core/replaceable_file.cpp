#include "gprmap/core/replaceable_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"

namespace gprmap {
namespace fs = std::filesystem;

void requireReplaceableFile(const fs::path& target, const char* kind,
                            const std::function<bool(const std::string& head)>& isSameKind) {
  requireOutputFolder(target);
  std::error_code ec;
  if (!fs::exists(target, ec) || fs::file_size(target, ec) == 0) return;
  std::string head(256, '\0');
  std::ifstream in(target, std::ios::binary);
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  if (!isSameKind(head))
    throw IoError(
        fmt::format("{}: exists and is not a {} file; not replaced (remove it, or name "
                    "another file)",
                    target.string(), kind));
}

}  // namespace gprmap
