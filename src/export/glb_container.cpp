#include "glb_container.h"

#include <cstdint>
#include <nlohmann/json.hpp>

#include "byte_writer.h"
#include "gprmap/core/error.h"

namespace gprmap::exporting {
namespace {

constexpr std::uint32_t kMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kVersion = 2;
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942;   // "BIN\0"

std::string padded(std::string s, char fill) {
  s.append((4 - s.size() % 4) % 4, fill);
  return s;
}

}  // namespace

std::string glbContainer(const nlohmann::json& gltf, const std::string& bin) {
  const std::string json_chunk = padded(gltf.dump(), ' ');
  const std::string bin_chunk = padded(bin, '\0');
  const std::size_t total = 12 + 8 + json_chunk.size() + (bin.empty() ? 0 : 8 + bin_chunk.size());
  if (total > UINT32_MAX) throw Error("a glTF tile over 4 GiB cannot be written as GLB");
  ByteWriter out;
  out.reserve(total);
  out.put(kMagic).put(kVersion).put(static_cast<std::uint32_t>(total));
  out.put(static_cast<std::uint32_t>(json_chunk.size())).put(kJsonChunk).bytes(json_chunk);
  if (!bin.empty())
    out.put(static_cast<std::uint32_t>(bin_chunk.size())).put(kBinChunk).bytes(bin_chunk);
  return out.str();
}

}  // namespace gprmap::exporting
