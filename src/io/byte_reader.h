#pragma once
// Bounds-checked reading of little- and big-endian values from a file's bytes, private to io.
// Every failure is a FormatError naming the file and what was being read.

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "gprmap/core/error.h"

namespace gprmap::io::detail {

/// Reads a whole file; IoError if it is missing or unreadable.
std::vector<std::uint8_t> readFileBytes(const std::filesystem::path& path);

class ByteReader {
 public:
  ByteReader(const std::vector<std::uint8_t>& bytes, std::string name)
      : bytes_(bytes), name_(std::move(name)) {}

  std::size_t size() const { return bytes_.size(); }
  const std::string& name() const { return name_; }
  const std::uint8_t* data() const { return bytes_.data(); }

  /// Throws unless [offset, offset + length) lies inside the file.
  void require(std::size_t offset, std::size_t length, const char* what) const {
    if (offset > bytes_.size() || length > bytes_.size() - offset) {
      throw FormatError(
          fmt::format("{}: file too short for {} ({} bytes needed at offset {}, "
                      "file has {})",
                      name_, what, length, offset, bytes_.size()));
    }
  }

  template <typename T>
  T le(std::size_t offset, const char* what) const {
    require(offset, sizeof(T), what);
    T v;
    std::memcpy(&v, bytes_.data() + offset, sizeof(T));
    return v;  // x86-64 is little-endian
  }

  template <typename T>
  T be(std::size_t offset, const char* what) const {
    require(offset, sizeof(T), what);
    std::uint8_t b[sizeof(T)];
    for (std::size_t k = 0; k < sizeof(T); ++k) b[k] = bytes_[offset + sizeof(T) - 1 - k];
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }

  /// Characters [offset, offset + length) up to the first NUL, trailing blanks removed.
  std::string text(std::size_t offset, std::size_t length, const char* what) const {
    require(offset, length, what);
    std::string s(reinterpret_cast<const char*>(bytes_.data() + offset), length);
    s.resize(std::strlen(s.c_str()));
    while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\n')) s.pop_back();
    return s;
  }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::string name_;
};

}  // namespace gprmap::io::detail
