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

}  // namespace gprmap::cli
