#pragma once
// Shared by the libFuzzer targets: the readers take paths, so each input is written to files in
// a private temporary folder. Inputs that need a companion text file carry it first, up to the
// first NUL byte.

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace gprmap::fuzz {

inline const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("gprmap_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path write(const std::string& name, const std::uint8_t* data,
                                   std::size_t size) {
  const auto path = folder() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Writes "text before the first NUL" to `text_name` and the rest to `data_name`.
inline std::filesystem::path writePair(const std::string& text_name, const std::string& data_name,
                                       const std::uint8_t* data, std::size_t size) {
  const void* nul = std::memchr(data, 0, size);
  const std::size_t split = nul ? static_cast<const std::uint8_t*>(nul) - data : size;
  write(text_name, data, split);
  const std::size_t rest = split < size ? split + 1 : size;
  return write(data_name, data + rest, size - rest);
}

}  // namespace gprmap::fuzz
