#include "vdb_layout.h"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>

#include "gprmap/core/error.h"

namespace gprmap::tiles::detail {
namespace {

constexpr std::int64_t kVdbMagic = 0x56444220;  // "VDB " as the first little-endian int64
constexpr std::uint32_t kOldestVersion = 222;   // compression flags moved into each grid
constexpr std::uint32_t kNewestVersion = 224;   // OpenVDB 10's
constexpr std::size_t kUuidBytes = 36;

/// A bounded little-endian reader over the file's bytes; every read names what it reads.
class LayoutReader {
 public:
  LayoutReader(const std::string& name, const std::string& bytes) : name_(name), bytes_(bytes) {}

  template <typename T>
  T number(const char* what) {
    require(sizeof(T), what);
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  void skip(std::size_t count, const char* what) {
    require(count, what);
    pos_ += count;
  }
  /// A string as OpenVDB writes it: a uint32 length, then the characters.
  void string(const char* what) { skip(number<std::uint32_t>(what), what); }
  /// A metadata map: an int32 count, then per entry a name, a type name and an int32-sized value.
  void metadata(const char* owner) {
    const std::int32_t count = number<std::int32_t>("metadata count");
    if (count < 0 || static_cast<std::size_t>(count) > remaining() / 12)
      fail(fmt::format("{} states {} metadata entries", owner, count));
    for (std::int32_t i = 0; i < count; ++i) {
      string("metadata name");
      string("metadata type");
      const std::int32_t size = number<std::int32_t>("metadata size");
      if (size < 0) fail(fmt::format("{} states a metadata value of {} bytes", owner, size));
      skip(static_cast<std::size_t>(size), "metadata value");
    }
  }
  /// Moves to an offset the file states, which must lie within it.
  void seek(std::int64_t offset, const char* what) {
    if (offset < 0 || static_cast<std::uint64_t>(offset) > bytes_.size())
      fail(fmt::format("its {} ({}) lies beyond the file's {} bytes", what, offset, bytes_.size()));
    pos_ = static_cast<std::size_t>(offset);
  }
  std::size_t position() const { return pos_; }
  [[noreturn]] void fail(const std::string& problem) const {
    throw FormatError(fmt::format("{}: unreadable tile: {}", name_, problem));
  }

 private:
  std::size_t remaining() const { return bytes_.size() - pos_; }
  void require(std::size_t count, const char* what) const {
    if (count > remaining())
      fail(fmt::format("its {} at byte {} needs {} bytes, {} are left", what, pos_, count,
                       remaining()));
  }

  const std::string& name_;
  const std::string& bytes_;
  std::size_t pos_ = 0;
};

}  // namespace

void requireVdbLayout(const std::string& name, const std::string& bytes) {
  LayoutReader in(name, bytes);
  if (bytes.size() < sizeof(std::int64_t) || in.number<std::int64_t>("magic") != kVdbMagic)
    in.fail("not an OpenVDB file");
  const auto version = in.number<std::uint32_t>("file version");
  if (version < kOldestVersion || version > kNewestVersion)
    in.fail(fmt::format("OpenVDB file version {} is not one gprmap writes ({}-{})", version,
                        kOldestVersion, kNewestVersion));
  in.skip(2 * sizeof(std::uint32_t), "library version");
  if (in.number<std::uint8_t>("grid offsets flag") == 0) in.fail("it has no grid offsets");
  in.skip(kUuidBytes, "UUID");
  in.metadata("the file");
  const std::int32_t grids = in.number<std::int32_t>("grid count");
  if (grids < 0) in.fail(fmt::format("it states {} grids", grids));
  for (std::int32_t g = 0; g < grids; ++g) {
    in.string("grid name");
    in.string("grid type");
    in.string("instance parent");
    const auto grid_pos = in.number<std::int64_t>("grid offset");
    const auto block_pos = in.number<std::int64_t>("block offset");
    const auto end_pos = in.number<std::int64_t>("end offset");
    if (grid_pos != static_cast<std::int64_t>(in.position()) || block_pos < grid_pos ||
        end_pos < block_pos)
      in.fail(fmt::format("grid {}'s offsets ({}, {}, {}) are out of order", g, grid_pos, block_pos,
                          end_pos));
    in.seek(end_pos, "grid end");
    in.seek(grid_pos, "grid offset");
    in.skip(sizeof(std::uint32_t), "grid compression");
    in.metadata("a grid");
    in.string("transform type");
    if (static_cast<std::int64_t>(in.position()) > block_pos)
      in.fail(fmt::format("grid {}'s header runs into its data", g));
    in.seek(end_pos, "grid end");
  }
}

}  // namespace gprmap::tiles::detail
