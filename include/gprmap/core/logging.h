#pragma once
/// \file
/// The logging facade. Library code logs through these functions only; the backend (spdlog,
/// writing to stderr) stays in src/core so that no public header depends on it. Thread safe.

#include <fmt/format.h>

#include <string_view>
#include <utility>

namespace gprmap::log {

enum class Level { kDebug, kInfo, kWarning, kError, kOff };

/// Sets the lowest level that is printed (default kInfo).
void setLevel(Level level);
/// Parses "debug", "info", "warning", "error" or "off"; throws ConfigError otherwise.
Level parseLevel(std::string_view name);
/// Writes one message at the given level.
void write(Level level, std::string_view message);

template <typename... Args>
void debug(fmt::format_string<Args...> f, Args&&... args) {
  write(Level::kDebug, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void info(fmt::format_string<Args...> f, Args&&... args) {
  write(Level::kInfo, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void warn(fmt::format_string<Args...> f, Args&&... args) {
  write(Level::kWarning, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void error(fmt::format_string<Args...> f, Args&&... args) {
  write(Level::kError, fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace gprmap::log
