#include <fmt/format.h>

#include "commands.h"
#include "gprmap/core/error.h"

namespace gprmap::cli {

Radargram takeChannel(io::GprFile& file, std::size_t channel, const std::string& path) {
  if (channel >= file.channels.size()) {
    throw ConfigError(fmt::format("{}: has {} channel(s), --channel {} requested", path,
                                  file.channels.size(), channel));
  }
  return std::move(file.channels[channel]);
}

std::pair<int, int> parseMinMax(const std::string& text, const std::string& flag) {
  const auto colon = text.find(':');
  try {
    const int lo = std::stoi(text.substr(0, colon));
    const int hi = colon == std::string::npos ? lo : std::stoi(text.substr(colon + 1));
    return {lo, hi};
  } catch (const std::exception&) {
    throw ConfigError(fmt::format("{} must be MIN:MAX, got '{}'", flag, text));
  }
}

}  // namespace gprmap::cli
