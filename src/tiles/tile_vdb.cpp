#include "tile_vdb.h"

#include <fmt/format.h>
#include <openvdb/openvdb.h>

#include <mutex>
#include <new>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/input_file.h"
#include "gprmap/core/text.h"
#include "gprmap/core/version.h"
#include "vdb_layout.h"

namespace gprmap::tiles::detail {
namespace {

constexpr int kTileFormatVersion = 1;

void initializeOpenVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::math::Transform::Ptr cellTransform(double voxel_size_m) {
  // Index coordinate (i, j, k) sits at the cell's centre, (i + 0.5) * voxel from the tile origin.
  auto xform = openvdb::math::Transform::createLinearTransform(voxel_size_m);
  xform->postTranslate(openvdb::Vec3d(0.5 * voxel_size_m));
  return xform;
}

openvdb::Coord coord(const CellIndex& c) { return openvdb::Coord(c.i, c.j, c.k); }

template <typename GridT>
typename GridT::Ptr makeGrid(const std::string& name, const openvdb::math::Transform::Ptr& xform,
                             typename GridT::ValueType background) {
  auto grid = GridT::create(background);
  grid->setName(name);
  grid->setTransform(xform);
  return grid;
}

template <typename GridT>
typename GridT::Ptr contributionGrid(const std::string& survey, const std::string& quantity,
                                     const openvdb::math::Transform::Ptr& xform,
                                     std::optional<int> class_id = std::nullopt) {
  std::string name = "contrib/" + survey + "/" + quantity;
  if (class_id) name += "/" + className(*class_id);
  auto grid = makeGrid<GridT>(name, xform, 0.0f);
  grid->insertMeta("survey", openvdb::StringMetadata(survey));
  grid->insertMeta("quantity", openvdb::StringMetadata(quantity));
  if (class_id) grid->insertMeta("class", openvdb::Int32Metadata(*class_id));
  return grid;
}

/// OpenVDB's message about a damaged file, on one line and at most 120 characters (it can quote
/// kilobytes of the file's bytes as a grid type's name).
std::string brief(const std::string& message) {
  std::string squeezed;
  for (char c : text::printable(message))
    if (!(c == ' ' && !squeezed.empty() && squeezed.back() == ' ')) squeezed += c;
  return text::clipped(std::move(squeezed), 120);
}

}  // namespace

std::size_t writeTileVdb(const TileContent& tile, const StoreOptions& options,
                         const std::filesystem::path& path) {
  initializeOpenVdb();
  const auto xform = cellTransform(options.tiling.voxel_size_m);
  openvdb::GridPtrVec grids;
  auto occupancy = makeGrid<openvdb::FloatGrid>("occupancy", xform, 0.0f);
  auto cls = makeGrid<openvdb::Int32Grid>("class", xform, 0);
  auto confidence = makeGrid<openvdb::FloatGrid>("confidence", xform, 0.0f);
  auto depth = makeGrid<openvdb::FloatGrid>("depth_m", xform, 0.0f);
  std::size_t occupied = 0;
  {
    auto a_occ = occupancy->getAccessor();
    auto a_cls = cls->getAccessor();
    auto a_conf = confidence->getAccessor();
    auto a_depth = depth->getAccessor();
    const std::vector<Cell> cells = fusedCells(tile, options.tiling, options.fusion);
    occupied = cells.size();
    for (const Cell& c : cells) {
      a_occ.setValue(coord(c.index), c.log_odds);
      a_cls.setValue(coord(c.index), c.class_id);
      a_conf.setValue(coord(c.index), c.confidence);
      a_depth.setValue(coord(c.index), c.depth_m);
    }
  }
  occupancy->insertMeta("units", openvdb::StringMetadata("log-odds"));
  cls->insertMeta("classes", openvdb::StringMetadata("schemas/classes.json"));
  depth->insertMeta("units", openvdb::StringMetadata("m below the ground surface"));
  for (auto g : {openvdb::GridBase::Ptr(occupancy), openvdb::GridBase::Ptr(cls),
                 openvdb::GridBase::Ptr(confidence), openvdb::GridBase::Ptr(depth)}) {
    grids.push_back(g);
  }
  nlohmann::json survey_ids = nlohmann::json::array();
  for (const auto& [id, cells] : tile.surveys) {
    if (cells.empty()) continue;
    survey_ids.push_back(id);
    auto log_odds = contributionGrid<openvdb::FloatGrid>(id, "log_odds", xform);
    auto depth_sum = contributionGrid<openvdb::FloatGrid>(id, "depth_sum_m", xform);
    std::vector<openvdb::FloatGrid::Ptr> evidence(classList().size());
    auto a_lo = log_odds->getAccessor();
    auto a_ds = depth_sum->getAccessor();
    for (const auto& [index, e] : cells) {
      a_lo.setValue(coord(index), e.log_odds);
      a_ds.setValue(coord(index), e.depth_sum_m);
      for (std::size_t k = 0; k < e.class_evidence.size(); ++k) {
        if (e.class_evidence[k] == 0.0f) continue;
        if (!evidence[k]) {
          evidence[k] =
              contributionGrid<openvdb::FloatGrid>(id, "evidence", xform, static_cast<int>(k));
        }
        evidence[k]->tree().setValue(coord(index), e.class_evidence[k]);
      }
    }
    grids.push_back(log_odds);
    grids.push_back(depth_sum);
    for (auto& g : evidence)
      if (g) grids.push_back(g);
  }
  openvdb::MetaMap meta;
  const Eigen::Vector3d origin = options.tiling.origin(tile.key);
  meta.insertMeta("gprmap_tile_format", openvdb::Int32Metadata(kTileFormatVersion));
  meta.insertMeta("writer", openvdb::StringMetadata(std::string("gprmap ") + versionString()));
  meta.insertMeta("crs", openvdb::StringMetadata(options.crs.name()));
  meta.insertMeta("tile_key", openvdb::StringMetadata(tile.key.name()));
  meta.insertMeta("tile_x", openvdb::Int32Metadata(tile.key.x));
  meta.insertMeta("tile_y", openvdb::Int32Metadata(tile.key.y));
  meta.insertMeta("origin_easting_m", openvdb::DoubleMetadata(origin.x()));
  meta.insertMeta("origin_northing_m", openvdb::DoubleMetadata(origin.y()));
  meta.insertMeta("tile_size_m", openvdb::DoubleMetadata(options.tiling.tile_size_m));
  meta.insertMeta("voxel_size_m", openvdb::DoubleMetadata(options.tiling.voxel_size_m));
  meta.insertMeta("heights", openvdb::StringMetadata("ellipsoidal (WGS84)"));
  meta.insertMeta("surveys", openvdb::StringMetadata(survey_ids.dump()));
  AtomicFile out(path);
  try {
    openvdb::io::File file(out.tempPath().string());
    file.write(grids, meta);
    file.close();
  } catch (const openvdb::Exception& e) {
    throw IoError(fmt::format("{}: cannot write tile: {}", path.string(), e.what()));
  }
  out.commit();
  return occupied;
}

TileContent readTileVdb(const std::filesystem::path& path, const StoreOptions& options,
                        const TileKey& key) {
  initializeOpenVdb();
  const std::string name = path.string();
  TileContent tile;
  tile.key = key;
  requireVdbLayout(name, readWholeFile(path));
  try {
    openvdb::io::File file(name);
    file.open(false);
    const openvdb::MetaMap::Ptr meta = file.getMetadata();
    auto text = [&](const char* field) {
      auto m = meta->getMetadata<openvdb::StringMetadata>(field);
      if (!m)
        throw FormatError(fmt::format("{}: not a gprmap tile (no '{}' metadata)", name, field));
      return m->value();
    };
    if (text("crs") != options.crs.name()) {
      throw FormatError(fmt::format("{}: tile CRS {} differs from the store's {}", name,
                                    text("crs"), options.crs.name()));
    }
    if (text("tile_key") != key.name()) {
      throw FormatError(
          fmt::format("{}: holds tile {}, expected {}", name, text("tile_key"), key.name()));
    }
    const auto voxel = meta->getMetadata<openvdb::DoubleMetadata>("voxel_size_m");
    if (!voxel || std::abs(voxel->value() - options.tiling.voxel_size_m) > 1e-9) {
      throw FormatError(fmt::format("{}: voxel size differs from the store's", name));
    }
    for (auto it = file.beginName(); it != file.endName(); ++it) {
      const openvdb::GridBase::Ptr base = file.readGrid(it.gridName());
      const auto survey = base->getMetadata<openvdb::StringMetadata>("survey");
      const auto quantity = base->getMetadata<openvdb::StringMetadata>("quantity");
      if (!survey || !quantity) continue;  // a fused grid: derived from the contributions
      const auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
      if (!grid) throw FormatError(fmt::format("{}: grid {} is not float", name, it.gridName()));
      SurveyCells& cells = tile.surveys[survey->value()];
      std::optional<std::size_t> class_slot;
      if (quantity->value() == "evidence") {
        const auto c = base->getMetadata<openvdb::Int32Metadata>("class");
        if (!c || c->value() < 0 || c->value() >= static_cast<int>(classList().size())) {
          throw FormatError(fmt::format("{}: grid {} names no known class", name, it.gridName()));
        }
        class_slot = static_cast<std::size_t>(c->value());
      }
      for (auto v = grid->cbeginValueOn(); v; ++v) {
        const openvdb::Coord xyz = v.getCoord();
        CellEvidence& e = cells[CellIndex{xyz.x(), xyz.y(), xyz.z()}];
        if (e.class_evidence.empty()) e.class_evidence.assign(classList().size(), 0.0f);
        if (quantity->value() == "log_odds") {
          e.log_odds = *v;
        } else if (quantity->value() == "depth_sum_m") {
          e.depth_sum_m = *v;
        } else if (class_slot) {
          e.class_evidence[*class_slot] = *v;
        }
      }
    }
    file.close();
  } catch (const openvdb::Exception& e) {
    throw FormatError(fmt::format("{}: unreadable tile: {}", name, brief(e.what())));
  } catch (const std::bad_alloc&) {  // a damaged length in a tree (vdb_layout.h checks the rest)
    throw FormatError(fmt::format("{}: unreadable tile: a length in it exceeds the memory", name));
  } catch (const std::length_error&) {
    throw FormatError(fmt::format("{}: unreadable tile: a length in it is impossible", name));
  }
  return tile;
}

}  // namespace gprmap::tiles::detail
