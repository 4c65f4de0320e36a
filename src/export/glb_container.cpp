#include "glb_container.h"

#include <cstdint>
#include <nlohmann/json.hpp>

#include "gprmap/core/error.h"

namespace gprmap::exporting {
namespace {

constexpr std::uint32_t kMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kVersion = 2;
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942;   // "BIN\0"

void putU32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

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
  std::string out;
  out.reserve(total);
  putU32(out, kMagic);
  putU32(out, kVersion);
  putU32(out, static_cast<std::uint32_t>(total));
  putU32(out, static_cast<std::uint32_t>(json_chunk.size()));
  putU32(out, kJsonChunk);
  out += json_chunk;
  if (!bin.empty()) {
    putU32(out, static_cast<std::uint32_t>(bin_chunk.size()));
    putU32(out, kBinChunk);
    out += bin_chunk;
  }
  return out;
}

}  // namespace gprmap::exporting
