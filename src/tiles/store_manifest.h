#pragma once
// The store's manifest, tileset.json (tiles/README.md, "Manifest"): what it records, read and
// validated, and written. Private to tiles.

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "gprmap/tiles/tile_store.h"

namespace gprmap::tiles::detail {

constexpr const char* kManifest = "tileset.json";
constexpr const char* kTileFolder = "tiles";  ///< the tiles' files, directly under it

/// What a manifest records: the store's options, its revision, its tiles and its surveys.
struct StoreManifest {
  StoreOptions options;
  std::int64_t revision = 0;
  std::map<TileKey, TileInfo> tiles;
  std::map<std::string, SurveyInfo> surveys;
};

/// Reads the manifest at `path` against tileset.schema.json; FormatError naming the file when its
/// options are impossible, its classes are not this gprmap's, a tile is listed twice or a tile
/// names a file that is not directly under tiles/ or that another entry names.
StoreManifest readStoreManifest(const std::filesystem::path& path);
/// The manifest as written, with each tile's bounds in metres and WGS84 degrees.
nlohmann::json storeManifestJson(const StoreManifest& m);

}  // namespace gprmap::tiles::detail
