#pragma once
/// \file
/// Conventions for component options (as in Ceres and nvblox): every component has a
/// `struct Options` with documented defaults and a `void validate() const` that throws
/// gprmap::ConfigError naming the offending field and value. The same field names are used in JSON
/// configs and CLI flags. These helpers keep those checks one line each and their messages uniform.

#include <fmt/format.h>

#include <string>
#include <string_view>

#include "gprmap/core/error.h"

namespace gprmap::options {

/// Throws ConfigError("<owner>.<field> must be > 0, got <value>") unless value > 0.
template <typename T>
void requirePositive(std::string_view owner, std::string_view field, T value) {
  if (!(value > T(0))) {
    throw ConfigError(fmt::format("{}.{} must be > 0, got {}", owner, field, value));
  }
}

/// Throws ConfigError unless value >= 0.
template <typename T>
void requireNonNegative(std::string_view owner, std::string_view field, T value) {
  if (!(value >= T(0))) {
    throw ConfigError(fmt::format("{}.{} must be >= 0, got {}", owner, field, value));
  }
}

/// Throws ConfigError unless lo <= value <= hi.
template <typename T>
void requireInRange(std::string_view owner, std::string_view field, T value, T lo, T hi) {
  if (!(value >= lo && value <= hi)) {
    throw ConfigError(
        fmt::format("{}.{} must be in [{}, {}], got {}", owner, field, lo, hi, value));
  }
}

}  // namespace gprmap::options
