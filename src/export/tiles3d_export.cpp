#include "gprmap/export/tiles3d_export.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>

#include "byte_writer.h"
#include "glb_container.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/geodesy.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/units.h"
#include "gprmap/core/version.h"

namespace gprmap::exporting {
namespace {

using nlohmann::json;

// glTF 2.0 enumerations.
constexpr int kUnsignedByte = 5121;
constexpr int kFloat = 5126;
constexpr int kArrayBuffer = 34962;
constexpr int kPointsMode = 0;

// Per point after the positions: RGBA8 colour, the class byte (3 bytes padding: every vertex
// attribute starts on 4 bytes), confidence and depth as float32.
constexpr std::size_t kAttributeStride = 16;

constexpr double kRadiansPerDegree = units::kPi / 180.0;

/// The east-north-up frame at a WGS84 position: its origin and axes (columns) in ECEF.
struct EnuFrame {
  Eigen::Vector3d origin_ecef;
  Eigen::Matrix3d axes;
};

EnuFrame enuFrameAt(const Geodetic& g) {
  return {geodeticToEcef(g), ecefToEnuRotation(g).transpose()};
}

std::array<double, 16> columnMajor(const EnuFrame& f) {
  std::array<double, 16> m{};
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[4 * c + r] = f.axes(r, c);
  for (int r = 0; r < 3; ++r) m[12 + r] = f.origin_ecef[r];
  m[15] = 1.0;
  return m;
}

/// The tile's middle, at the middle of its cells' heights: the origin of its frame.
Eigen::Vector3d frameOrigin_P(const std::vector<tiles::Cell>& cells, const tiles::TileKey& key,
                              const tiles::StoreOptions& store) {
  double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  for (const tiles::Cell& c : cells) {
    z_min = std::min(z_min, c.centre_P.z());
    z_max = std::max(z_max, c.centre_P.z());
  }
  const double half = 0.5 * store.tiling.tile_size_m;
  return store.tiling.origin(key) + Eigen::Vector3d(half, half, 0.5 * (z_min + z_max));
}

json glTFDocument(std::size_t n, const Eigen::Vector3f& gl_min, const Eigen::Vector3f& gl_max) {
  const std::size_t positions_bytes = 12 * n;
  const std::size_t attribute_bytes = kAttributeStride * n;
  const json accessors = json::array({
      {{"bufferView", 0},
       {"componentType", kFloat},
       {"count", n},
       {"type", "VEC3"},
       {"min", {gl_min.x(), gl_min.y(), gl_min.z()}},
       {"max", {gl_max.x(), gl_max.y(), gl_max.z()}}},
      {{"bufferView", 1},
       {"byteOffset", 0},
       {"componentType", kUnsignedByte},
       {"normalized", true},
       {"count", n},
       {"type", "VEC4"}},
      {{"bufferView", 1},
       {"byteOffset", 4},
       {"componentType", kUnsignedByte},
       {"count", n},
       {"type", "SCALAR"}},
      {{"bufferView", 1},
       {"byteOffset", 8},
       {"componentType", kFloat},
       {"count", n},
       {"type", "SCALAR"}},
      {{"bufferView", 1},
       {"byteOffset", 12},
       {"componentType", kFloat},
       {"count", n},
       {"type", "SCALAR"}},
  });
  return {
      {"asset", {{"version", "2.0"}, {"generator", std::string("gprmap ") + versionString()}}},
      {"extensionsUsed", {"KHR_materials_unlit"}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}, {"name", "occupied cells"}}}},
      {"materials",
       {{{"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}},
         {"extensions", {{"KHR_materials_unlit", json::object()}}}}}},
      {"meshes",
       {{{"primitives",
          {{{"attributes",
             {{"POSITION", 0},
              {"COLOR_0", 1},
              {"_CLASS_ID", 2},
              {"_CONFIDENCE", 3},
              {"_DEPTH", 4}}},
            {"material", 0},
            {"mode", kPointsMode}}}}}}},
      {"accessors", accessors},
      {"bufferViews",
       {{{"buffer", 0},
         {"byteOffset", 0},
         {"byteLength", positions_bytes},
         {"target", kArrayBuffer}},
        {{"buffer", 0},
         {"byteOffset", positions_bytes},
         {"byteLength", attribute_bytes},
         {"byteStride", kAttributeStride},
         {"target", kArrayBuffer}}}},
      {"buffers", {{{"byteLength", positions_bytes + attribute_bytes}}}},
  };
}

/// WGS84 bounds of the children's boxes, longitudes unwrapped around a reference meridian so that
/// a store across the antimeridian gets a region whose west lies east of its east (3D Tiles'
/// convention), not one around the globe.
class RegionBounds {
 public:
  explicit RegionBounds(double reference_longitude_deg) : reference_(reference_longitude_deg) {}
  void add(const Geodetic& g) {
    const double lon = std::remainder(g.longitude_deg - reference_, 360.0);
    west_ = std::min(west_, lon);
    east_ = std::max(east_, lon);
    south_ = std::min(south_, g.latitude_deg);
    north_ = std::max(north_, g.latitude_deg);
    low_ = std::min(low_, g.height_m);
    high_ = std::max(high_, g.height_m);
  }
  void add(const RegionBounds& other) {
    west_ = std::min(west_, other.west_);
    east_ = std::max(east_, other.east_);
    south_ = std::min(south_, other.south_);
    north_ = std::max(north_, other.north_);
    low_ = std::min(low_, other.low_);
    high_ = std::max(high_, other.high_);
  }
  json region() const {
    auto wrapped = [&](double lon) {
      return std::remainder(lon + reference_, 360.0) * kRadiansPerDegree;
    };
    return {wrapped(west_), south_ * kRadiansPerDegree,
            wrapped(east_), north_ * kRadiansPerDegree,
            low_,           high_};
  }

 private:
  double reference_;
  double west_ = std::numeric_limits<double>::infinity(), east_ = -west_;
  double south_ = west_, north_ = -west_, low_ = west_, high_ = -west_;
};

/// A leaf's region: its box's corners and its cells' own extent (a tangent-plane box's lowest and
/// northernmost points need not be corners: on a big tile the middle of its floor lies lower).
void addLeaf(const GlbTile& t, RegionBounds& bounds) {
  bounds.add(t.cells_low_sw);
  bounds.add(t.cells_high_ne);
  const Eigen::Map<const Eigen::Matrix4d> transform(t.transform.data());
  const Eigen::Vector3d centre(t.box[0], t.box[1], t.box[2]);
  const Eigen::Vector3d half(t.box[3], t.box[7], t.box[11]);
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d local = centre + Eigen::Vector3d((corner & 1) ? half.x() : -half.x(),
                                                           (corner & 2) ? half.y() : -half.y(),
                                                           (corner & 4) ? half.z() : -half.z());
    bounds.add(ecefToGeodetic((transform * local.homogeneous()).head<3>()));
  }
}

/// A store tile as a leaf of the tileset: its node (transform, box, content) and its region.
struct Leaf {
  tiles::TileKey key;
  json node;
  RegionBounds bounds;
};

/// Quadrants of this many tiles a side (820 m of 25.6 m tiles, up to 1024 leaves, about 1 MB)
/// below the root are external tilesets of their own, so that a viewer reads only the parts of a
/// big store's hierarchy it opens.
constexpr std::int64_t kExternalSpan = 32;

/// Content URIs are relative to the tileset file that holds them: those of an external tileset in
/// `tilesets/` reach the tiles through "../".
void rebase(json& node) {
  if (node.contains("content"))
    node["content"]["uri"] = "../" + node["content"]["uri"].get<std::string>();
  if (node.contains("children"))
    for (json& child : node["children"]) rebase(child);
}

/// A tileset file of the export other than tileset.json: its name in the folder and content.
struct ExternalTileset {
  std::string file;
  json tileset;
};

json tilesetDocument(const json& root, std::int64_t revision) {
  return {{"asset",
           {{"version", "1.1"},
            {"generator", std::string("gprmap ") + versionString()},
            {"tilesetVersion", std::to_string(revision)}}},
          {"geometricError", root["geometricError"]},
          {"root", root}};
}

/// The tileset's hierarchy: a quadtree over the store's tile keys. A node holding more than one
/// tile splits its square of keys into four; inner nodes have no content, only the region of what
/// lies below them and a geometric error of their side, so that a viewer opens only the parts of
/// a city-sized store that are in view and near enough. Quadrants of kExternalSpan tiles below
/// the root go to external tilesets (`tilesets/<x>_<y>.json`), referenced by a node's content.
struct Quadtree {
  double tile_size_m;
  double reference_deg;
  std::int64_t revision;
  std::vector<ExternalTileset>* external;

  json parentOf(json children, const RegionBounds& bounds, std::int64_t span) const {
    return {{"boundingVolume", {{"region", bounds.region()}}},
            {"geometricError", static_cast<double>(span) * tile_size_m},
            {"refine", "ADD"},
            {"children", std::move(children)}};
  }

  std::pair<json, RegionBounds> node(const std::vector<const Leaf*>& leaves, std::int64_t x0,
                                     std::int64_t y0, std::int64_t span, int depth = 0) const {
    if (leaves.size() == 1) {
      // A tile alone in a big quadrant opens with its neighbourhood's tiles (under an error of
      // two tiles), not as soon as the big quadrant does.
      const Leaf& leaf = *leaves.front();
      if (span <= 2) return {leaf.node, leaf.bounds};
      return {parentOf(json::array({leaf.node}), leaf.bounds, 2), leaf.bounds};
    }
    const std::int64_t half = span / 2;
    RegionBounds bounds(reference_deg);
    json children = json::array();
    for (int quadrant = 0; quadrant < 4; ++quadrant) {
      const std::int64_t qx = x0 + (quadrant & 1) * half, qy = y0 + (quadrant >> 1) * half;
      std::vector<const Leaf*> inside;
      for (const Leaf* l : leaves) {
        if (l->key.x >= qx && l->key.x < qx + half && l->key.y >= qy && l->key.y < qy + half)
          inside.push_back(l);
      }
      if (inside.empty()) continue;
      auto [child, child_bounds] = node(inside, qx, qy, half, depth + 1);
      children.push_back(std::move(child));
      bounds.add(child_bounds);
    }
    json inner = parentOf(std::move(children), bounds, span);
    if (depth == 0 || span != kExternalSpan) return {inner, bounds};
    const std::string file = fmt::format("tilesets/{}_{}.json", x0, y0);
    json reference = {{"boundingVolume", inner["boundingVolume"]},
                      {"geometricError", inner["geometricError"]},
                      {"refine", "ADD"},
                      {"content", {{"uri", file}}}};
    rebase(inner);
    external->push_back({file, tilesetDocument(inner, revision)});
    return {reference, bounds};
  }
};

/// glTF's COLOR_0 is linear; a class colour is sRGB (IEC 61966-2-1's transfer function undone),
/// so that a viewer, which turns linear colours back to sRGB, shows the class colour.
std::array<std::uint8_t, 4> linearColour(int class_id) {
  std::array<std::uint8_t, 4> rgba = classColour(class_id);
  for (int i = 0; i < 3; ++i) {
    const double v = rgba[i] / 255.0;
    const double linear = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    rgba[i] = static_cast<std::uint8_t>(std::lround(255.0 * linear));
  }
  return rgba;
}

}  // namespace

std::array<std::uint8_t, 4> classColour(int class_id) {
  static const std::array<std::array<std::uint8_t, 4>, 6> kColours = {{
      {150, 150, 150, 255},  // soil
      {30, 100, 230, 255},   // pipe
      {230, 30, 30, 255},    // cable
      {150, 100, 50, 255},   // stone
      {150, 60, 200, 255},   // board
      {40, 210, 220, 255},   // void
  }};
  if (class_id < 0 || class_id >= static_cast<int>(kColours.size())) return kColours[0];
  return kColours[static_cast<std::size_t>(class_id)];
}

GlbTile encodeGlbTile(const std::vector<tiles::Cell>& cells, const tiles::TileKey& key,
                      const tiles::StoreOptions& store) {
  if (cells.empty()) throw ConfigError(fmt::format("tile {}: no cells to encode", key.name()));
  for (const tiles::Cell& c : cells) {
    if (c.tile != key) {
      throw ConfigError(fmt::format("tile {}: cell of tile {} given", key.name(), c.tile.name()));
    }
  }
  const Geodetic frame_origin = store.crs.toGeodetic(frameOrigin_P(cells, key, store));
  const EnuFrame frame = enuFrameAt(frame_origin);
  ByteWriter positions, attributes;
  positions.reserve(12 * cells.size());
  attributes.reserve(kAttributeStride * cells.size());
  Eigen::Vector3f gl_min = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f gl_max = -gl_min;
  Eigen::Vector3d enu_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d enu_max = -enu_min;
  const double frame_lon = frame_origin.longitude_deg;
  Eigen::Vector3d geo_min = enu_min, geo_max = enu_max;  // latitude, longitude from the frame's, h
  for (const tiles::Cell& c : cells) {
    const Geodetic g = store.crs.toGeodetic(c.centre_P);
    const Eigen::Vector3d geo(g.latitude_deg, std::remainder(g.longitude_deg - frame_lon, 360.0),
                              g.height_m);
    geo_min = geo_min.cwiseMin(geo);
    geo_max = geo_max.cwiseMax(geo);
    const Eigen::Vector3d ecef = geodeticToEcef(g);
    const Eigen::Vector3d enu = frame.axes.transpose() * (ecef - frame.origin_ecef);
    enu_min = enu_min.cwiseMin(enu);
    enu_max = enu_max.cwiseMax(enu);
    const Eigen::Vector3f gl(static_cast<float>(enu.x()), static_cast<float>(enu.z()),
                             static_cast<float>(-enu.y()));
    gl_min = gl_min.cwiseMin(gl);
    gl_max = gl_max.cwiseMax(gl);
    positions.put(gl.x()).put(gl.y()).put(gl.z());
    attributes.put(linearColour(c.class_id)).put(static_cast<std::uint8_t>(c.class_id)).zeros(3);
    attributes.put(c.confidence).put(c.depth_m);
  }
  GlbTile tile;
  tile.key = key;
  tile.points = cells.size();
  tile.transform = columnMajor(frame);
  // A cell is a cube around its centre, turned by the grid convergence in this frame: half its
  // diagonal on every side holds it.
  const double margin = 0.5 * std::sqrt(3.0) * store.tiling.voxel_size_m;
  const Eigen::Vector3d centre = 0.5 * (enu_min + enu_max);
  const Eigen::Vector3d half = 0.5 * (enu_max - enu_min) + Eigen::Vector3d::Constant(margin);
  tile.box = {centre.x(), centre.y(), centre.z(), half.x(), 0, 0, 0, half.y(), 0, 0, 0, half.z()};
  // The margin in degrees, on the smallest radius of curvature the ellipsoid has (6335 km).
  const double margin_deg = margin / 6.335e6 / kRadiansPerDegree;
  const double lon_margin_deg =
      margin_deg /
      std::cos(std::max(std::abs(geo_min.x()), std::abs(geo_max.x())) * kRadiansPerDegree);
  tile.cells_low_sw = {geo_min.x() - margin_deg, frame_lon + geo_min.y() - lon_margin_deg,
                       geo_min.z() - margin};
  tile.cells_high_ne = {geo_max.x() + margin_deg, frame_lon + geo_max.y() + lon_margin_deg,
                        geo_max.z() + margin};
  tile.bytes =
      glbContainer(glTFDocument(cells.size(), gl_min, gl_max), positions.str() + attributes.str());
  return tile;
}

Tiles3dExportReport exportTiles3d(const tiles::TileStore& store,
                                  const std::filesystem::path& folder) {
  const tiles::StoreOptions& options = store.options();
  const std::vector<tiles::TileInfo> store_tiles = store.tiles();
  if (std::all_of(store_tiles.begin(), store_tiles.end(),
                  [](const tiles::TileInfo& t) { return t.cells == 0; })) {
    throw ConfigError(
        fmt::format("{}: the store has no occupied cells: a 3D Tiles tileset needs at least one",
                    store.folder().string()));
  }
  std::error_code ec;
  if (std::filesystem::exists(folder / "tileset.json", ec) &&
      !std::filesystem::exists(folder / "gprmap_3dtiles.json", ec)) {
    throw IoError(fmt::format(
        "{}: holds a tileset.json that is no 3D Tiles export of gprmap's (a tile store?); give "
        "another folder",
        folder.string()));
  }
  std::filesystem::create_directories(folder / "tiles", ec);
  if (ec) throw IoError(fmt::format("{}: cannot create folder: {}", folder.string(), ec.message()));
  Tiles3dExportReport report;
  const double reference_deg = options.crs.centralMeridian_deg();
  std::vector<Leaf> leaves;
  json index_tiles = json::array();
  for (const tiles::TileInfo& info : store_tiles) {
    throwIfInterrupted("export 3dtiles");
    const std::vector<tiles::Cell> cells = store.cellsOfTile(info.key);
    if (cells.empty()) continue;
    const GlbTile tile = encodeGlbTile(cells, info.key, options);
    const std::string file = "tiles/" + info.key.name() + ".glb";
    writeFileAtomically(folder / file, tile.bytes);
    Leaf leaf{info.key,
              {{"transform", tile.transform},
               {"boundingVolume", {{"box", tile.box}}},
               {"geometricError", 0.0},
               {"content", {{"uri", file}}}},
              RegionBounds(reference_deg)};
    addLeaf(tile, leaf.bounds);
    leaves.push_back(std::move(leaf));
    index_tiles.push_back({{"key", {info.key.x, info.key.y}},
                           {"file", file},
                           {"points", tile.points},
                           {"bytes", tile.bytes.size()}});
    ++report.tiles;
    report.points += tile.points;
    report.bytes += tile.bytes.size();
  }
  if (report.tiles == 0)  // the manifest counted cells its tiles do not hold
    throw FormatError(fmt::format("{}: its tiles hold none of the cells the manifest counts",
                                  store.folder().string()));
  std::int64_t x_min = leaves.front().key.x, x_max = x_min, y_min = leaves.front().key.y,
               y_max = y_min;
  for (const Leaf& l : leaves) {
    x_min = std::min<std::int64_t>(x_min, l.key.x);
    x_max = std::max<std::int64_t>(x_max, l.key.x);
    y_min = std::min<std::int64_t>(y_min, l.key.y);
    y_max = std::max<std::int64_t>(y_max, l.key.y);
  }
  std::int64_t span = 1;
  while (span < std::max(x_max - x_min, y_max - y_min) + 1) span *= 2;
  std::vector<const Leaf*> all;
  for (const Leaf& l : leaves) all.push_back(&l);
  std::vector<ExternalTileset> external;
  const Quadtree tree{options.tiling.tile_size_m, reference_deg, store.revision(), &external};
  json root = tree.node(all, x_min, y_min, span).first;
  if (leaves.size() == 1) root = tree.parentOf(json::array({root}), leaves.front().bounds, 1);
  json external_files = json::array();
  if (!external.empty()) std::filesystem::create_directories(folder / "tilesets", ec);
  for (const ExternalTileset& e : external) {
    throwIfInterrupted("export 3dtiles");
    writeFileAtomically(folder / e.file, e.tileset.dump() + "\n");
    external_files.push_back(e.file);
  }
  throwIfInterrupted("export 3dtiles");
  writeFileAtomically(folder / "tileset.json",
                      tilesetDocument(root, store.revision()).dump() + "\n");
  json classes = json::array();
  for (const ClassInfo& c : classList()) {
    const auto rgba = classColour(c.id);
    classes.push_back({{"id", c.id}, {"name", c.name}, {"rgba", rgba}});
  }
  const json index = {{"format", "gprmap 3d tiles export"},
                      {"writer", std::string("gprmap ") + versionString()},
                      {"crs", options.crs.name()},
                      {"store_revision", store.revision()},
                      {"tileset", "tileset.json"},
                      {"external_tilesets", external_files},
                      {"attributes", {"_CLASS_ID", "_CONFIDENCE", "_DEPTH"}},
                      {"classes", classes},
                      {"tiles", index_tiles}};
  writeFileAtomically(folder / "gprmap_3dtiles.json", index.dump(1) + "\n");
  return report;
}

}  // namespace gprmap::exporting
