#include "vdb_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <string>

#include "gprmap/core/error.h"
#include "gprmap/core/text.h"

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
  std::string string(const char* what) {
    const auto length = number<std::uint32_t>(what);
    require(length, what);
    std::string text = bytes_.substr(pos_, length);
    pos_ += length;
    return text;
  }
  /// A metadata map: a uint32 count, then per entry a name, a type name and a uint32-sized value.
  /// OpenVDB reads a value of a fixed-size type by its type's size, whatever size the file states,
  /// and a `__delayedload` value by the counts inside it: both must agree with the stated size, or
  /// the next length OpenVDB reads is one this walk never saw.
  void metadata(const std::string& owner) {
    const auto count = number<std::uint32_t>("metadata count");
    if (count > remaining() / 12) fail(fmt::format("{} states {} metadata entries", owner, count));
    for (std::uint32_t i = 0; i < count; ++i) {
      const std::string name = string("metadata name");
      const std::string type = string("metadata type");
      const auto size = number<std::uint32_t>("metadata size");
      require(size, "metadata value");
      const std::optional<std::size_t> fixed = fixedSize(type);
      if (fixed && size != *fixed)
        fail(fmt::format("{}'s metadata '{}' of type {} states {} bytes, not {}", owner,
                         text::clipped(name, 40), type, size, *fixed));
      if (type == "__delayedload") delayedLoad(owner, size);
      skip(size, "metadata value");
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
  /// The bytes OpenVDB 10 reads for a value of a fixed-size metadata type; none for a string, an
  /// unknown type (both read by the stated size) or `__delayedload`.
  static std::optional<std::size_t> fixedSize(const std::string& type) {
    static const std::map<std::string, std::size_t> sizes = {
        {"bool", 1},   {"int32", 4},  {"float", 4},  {"int64", 8},  {"double", 8}, {"vec2i", 8},
        {"vec2s", 8},  {"vec2d", 16}, {"vec3i", 12}, {"vec3s", 12}, {"vec3d", 24}, {"vec4i", 16},
        {"vec4s", 16}, {"vec4d", 32}, {"mat4s", 64}, {"mat4d", 128}};
    const auto it = sizes.find(type);
    if (it == sizes.end()) return std::nullopt;
    return it->second;
  }
  /// A `__delayedload` value of `size` bytes (a leaf count, then the leaves' masks and compressed
  /// sizes, each block raw or blosc-compressed): OpenVDB sizes its buffers by the count and the
  /// block lengths inside, not by `size`. Leaves here are at most the file's bytes, and every
  /// block lies within the value. Reads nothing (the caller skips the value).
  void delayedLoad(const std::string& owner, std::uint32_t size) const {
    if (size == 0) return;
    const std::string bytes = bytes_.substr(pos_, size);  // require()d by the caller
    LayoutReader value(name_, bytes);
    const auto leaves = value.number<std::uint32_t>("delayed-load leaf count");
    if (leaves > bytes_.size())
      fail(fmt::format("{}'s delayed-load metadata states {} leaves in a file of {} bytes", owner,
                       leaves, bytes_.size()));
    // A block: raw (length field 0: `leaves` entries of `entry` bytes) or blosc-compressed (its
    // 16-byte header states the uncompressed bytes at offset 4: the entries' bytes, or up to 128
    // when OpenVDB padded a short block before compressing it).
    const auto block = [&](std::uint32_t compressed, std::size_t entry, const char* what) {
      if (compressed == 0) {
        value.skip(std::size_t{leaves} * entry, what);
        return;
      }
      if (compressed < 16)
        fail(fmt::format("{}'s delayed-load metadata holds a damaged compressed block", owner));
      value.skip(4, what);
      if (value.number<std::uint32_t>(what) >
          std::max<std::uint64_t>(std::uint64_t{leaves} * entry, 128))
        fail(fmt::format("{}'s delayed-load metadata holds a damaged compressed block", owner));
      value.skip(compressed - 8, what);
    };
    block(value.number<std::uint32_t>("delayed-load mask length"), 1, "delayed-load masks");
    const auto sizes = value.number<std::uint32_t>("delayed-load sizes length");
    if (sizes != 0xFFFFFFFFu)  // else no compressed sizes stored
      block(sizes, 8, "delayed-load compressed sizes");
  }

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
    const std::string grid = "grid '" + text::clipped(in.string("grid name"), 40) + "'";
    in.string("grid type");
    // An instance shares its parent's tree: OpenVDB writes no block offset for it (0).
    const bool instance = !in.string("instance parent").empty();
    const auto grid_pos = in.number<std::int64_t>("grid offset");
    const auto block_pos = in.number<std::int64_t>("block offset");
    const auto end_pos = in.number<std::int64_t>("end offset");
    const std::int64_t data_pos = instance && block_pos == 0 ? end_pos : block_pos;
    if (grid_pos != static_cast<std::int64_t>(in.position()) || data_pos < grid_pos ||
        end_pos < data_pos)
      in.fail(fmt::format("{}'s offsets ({}, {}, {}) are out of order", grid, grid_pos, block_pos,
                          end_pos));
    in.seek(end_pos, "grid end");
    in.seek(grid_pos, "grid offset");
    in.skip(sizeof(std::uint32_t), "grid compression");
    in.metadata(grid);
    in.string("transform type");
    if (static_cast<std::int64_t>(in.position()) > data_pos)
      in.fail(fmt::format("{}'s header runs into its data", grid));
    in.seek(end_pos, "grid end");
  }
}

}  // namespace gprmap::tiles::detail
