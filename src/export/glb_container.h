#pragma once
// The binary glTF container (glTF 2.0, "GLB File Format Specification"): a 12-byte header, a JSON
// chunk padded with spaces and a BIN chunk padded with zeros, each to 4 bytes.

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace gprmap::exporting {

/// The GLB bytes of `gltf` (whose buffers[0].byteLength must be bin.size()) and `bin`.
std::string glbContainer(const nlohmann::json& gltf, const std::string& bin);

}  // namespace gprmap::exporting
