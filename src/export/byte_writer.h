#pragma once
// Little-endian binary fields into a byte string, for the binary formats the exports write (GLB,
// LAS, the Draco stream's framing): all little-endian, as is every machine gprmap builds for.

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string>
#include <type_traits>

namespace gprmap::exporting {

static_assert(sizeof(char) == 1);

class ByteWriter {
 public:
  void reserve(std::size_t n) { s_.reserve(n); }
  /// The bytes of `v` as they lie in memory (little-endian here), any trivially copyable type.
  template <typename T>
  ByteWriter& put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s_.append(b, sizeof(T));
    return *this;
  }
  /// A fixed-size character field, zero-padded (and cut to `n`).
  ByteWriter& text(const std::string& t, std::size_t n) {
    s_.append(t.substr(0, n));
    s_.append(n - std::min(n, t.size()), '\0');
    return *this;
  }
  ByteWriter& zeros(std::size_t n) {
    s_.append(n, '\0');
    return *this;
  }
  ByteWriter& bytes(const std::string& b) {
    s_ += b;
    return *this;
  }
  const std::string& str() const { return s_; }
  std::size_t size() const { return s_.size(); }

 private:
  std::string s_;
};

}  // namespace gprmap::exporting
