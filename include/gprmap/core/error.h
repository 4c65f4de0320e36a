#pragma once
/// \file
/// The error hierarchy of gprmap. The library reports every failure by throwing one of these with
/// a message that names the file, field and value involved; only the CLI catches them, prints one
/// line and exits non-zero.

#include <stdexcept>
#include <string>

namespace gprmap {

/// Base class of every error gprmap throws on purpose.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A file could not be opened, read, written or renamed.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A file was readable but its content is malformed (bad header, unknown command, bad value).
class FormatError : public Error {
 public:
  using Error::Error;
};

/// Options or parameters are impossible or inconsistent (negative size, unknown name, ...).
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// Long-running work was cancelled through its CancellationToken.
class CancelledError : public Error {
 public:
  using Error::Error;
};

}  // namespace gprmap
