#include "gprmap/export/draco_export.h"

#include <draco/compression/encode.h>
#include <draco/point_cloud/point_cloud_builder.h>
#include <fmt/format.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "byte_writer.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/version.h"

namespace gprmap::exporting {
namespace {

using nlohmann::json;

constexpr char kStreamMagic[8] = {'G', 'P', 'R', 'M', 'D', 'R', 'C', '1'};
constexpr std::size_t kRawBytesPerPoint = 3 * 4 + 1 + 4 + 4;

void nameAttribute(draco::PointCloud& pc, int att_id, const char* name) {
  auto meta = std::make_unique<draco::AttributeMetadata>();
  meta->AddEntryString("name", name);
  pc.AddAttributeMetadata(att_id, std::move(meta));
}

json tileHeader(const DracoTile& t, const tiles::StoreOptions& store) {
  return {
      {"key", {t.key.x, t.key.y}}, {"file", t.key.name() + ".drc"},
      {"crs", store.crs.name()},   {"origin_m", {t.origin_m.x(), t.origin_m.y(), t.origin_m.z()}},
      {"points", t.points},        {"bytes", t.bytes.size()}};
}

template <typename Sink>
DracoExportReport forEachTile(const tiles::TileStore& store, const DracoOptions& options,
                              Sink sink) {
  options.validate();
  DracoExportReport report;
  for (const tiles::TileInfo& info : store.tiles()) {
    throwIfInterrupted("export draco");
    const std::vector<tiles::Cell> cells = store.cellsOfTile(info.key);
    if (cells.empty()) continue;
    const DracoTile tile = encodeDracoTile(cells, info.key, store.options().tiling.origin(info.key),
                                           store.options(), options);
    sink(tile);
    ++report.tiles;
    report.points += tile.points;
    report.bytes += tile.bytes.size();
    report.raw_bytes += tile.points * kRawBytesPerPoint;
  }
  return report;
}

}  // namespace

void DracoOptions::validate() const {
  if (position_quantization_bits < 1 || position_quantization_bits > 30) {
    throw ConfigError(fmt::format("position quantization must be 1..30 bits, got {}",
                                  position_quantization_bits));
  }
  if (attribute_quantization_bits < 1 || attribute_quantization_bits > 30) {
    throw ConfigError(fmt::format("attribute quantization must be 1..30 bits, got {}",
                                  attribute_quantization_bits));
  }
  if (speed < 0 || speed > 10)
    throw ConfigError(fmt::format("Draco speed must be 0..10, got {}", speed));
}

DracoTile encodeDracoTile(const std::vector<tiles::Cell>& cells, const tiles::TileKey& key,
                          const Eigen::Vector3d& origin_m, const tiles::StoreOptions& store,
                          const DracoOptions& options) {
  options.validate();
  const auto n = static_cast<draco::PointIndex::ValueType>(cells.size());
  std::vector<float> xyz(3 * cells.size()), confidence(cells.size()), depth(cells.size());
  std::vector<std::uint8_t> cls(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i].tile != key) {
      throw ConfigError(
          fmt::format("tile {}: cell of tile {} given", key.name(), cells[i].tile.name()));
    }
    const Eigen::Vector3f local = (cells[i].centre_P - origin_m).cast<float>();
    xyz[3 * i] = local.x();
    xyz[3 * i + 1] = local.y();
    xyz[3 * i + 2] = local.z();
    cls[i] = static_cast<std::uint8_t>(cells[i].class_id);
    confidence[i] = cells[i].confidence;
    depth[i] = cells[i].depth_m;
  }
  draco::PointCloudBuilder builder;
  builder.Start(n);
  const int pos = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  const int cls_att = builder.AddAttribute(draco::GeometryAttribute::GENERIC, 1, draco::DT_UINT8);
  const int conf_att =
      builder.AddAttribute(draco::GeometryAttribute::GENERIC, 1, draco::DT_FLOAT32);
  const int depth_att =
      builder.AddAttribute(draco::GeometryAttribute::GENERIC, 1, draco::DT_FLOAT32);
  builder.SetAttributeValuesForAllPoints(pos, xyz.data(), 3 * sizeof(float));
  builder.SetAttributeValuesForAllPoints(cls_att, cls.data(), 1);
  builder.SetAttributeValuesForAllPoints(conf_att, confidence.data(), sizeof(float));
  builder.SetAttributeValuesForAllPoints(depth_att, depth.data(), sizeof(float));
  std::unique_ptr<draco::PointCloud> pc = builder.Finalize(false);
  if (!pc) throw Error(fmt::format("tile {}: Draco could not build the point cloud", key.name()));
  auto geometry_meta = std::make_unique<draco::GeometryMetadata>();
  geometry_meta->AddEntryString("crs", store.crs.name());
  geometry_meta->AddEntryString("tile_key", key.name());
  geometry_meta->AddEntryDoubleArray("origin_m", {origin_m.x(), origin_m.y(), origin_m.z()});
  pc->AddMetadata(std::move(geometry_meta));
  nameAttribute(*pc, cls_att, "class");
  nameAttribute(*pc, conf_att, "confidence");
  nameAttribute(*pc, depth_att, "depth_m");

  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION,
                                   options.position_quantization_bits);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::GENERIC,
                                   options.attribute_quantization_bits);
  encoder.SetSpeedOptions(options.speed, options.speed);
  encoder.SetEncodingMethod(draco::POINT_CLOUD_KD_TREE_ENCODING);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodePointCloudToBuffer(*pc, &buffer);
  if (!status.ok()) {
    throw Error(
        fmt::format("tile {}: Draco encoding failed: {}", key.name(), status.error_msg_string()));
  }
  DracoTile tile;
  tile.key = key;
  tile.origin_m = origin_m;
  tile.points = cells.size();
  tile.bytes.assign(buffer.data(), buffer.size());
  return tile;
}

DracoExportReport exportDraco(const tiles::TileStore& store, const std::filesystem::path& folder,
                              const DracoOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw IoError(fmt::format("{}: cannot create folder: {}", folder.string(), ec.message()));
  json tiles = json::array();
  DracoExportReport report = forEachTile(store, options, [&](const DracoTile& t) {
    writeFileAtomically(folder / (t.key.name() + ".drc"), t.bytes);
    tiles.push_back(tileHeader(t, store.options()));
  });
  const json index = {{"format", "gprmap draco export"},
                      {"writer", std::string("gprmap ") + versionString()},
                      {"crs", store.options().crs.name()},
                      {"store_revision", store.revision()},
                      {"position_quantization_bits", options.position_quantization_bits},
                      {"attribute_quantization_bits", options.attribute_quantization_bits},
                      {"speed", options.speed},
                      {"attributes", {"class", "confidence", "depth_m"}},
                      {"tiles", tiles}};
  writeFileAtomically(folder / "draco_index.json", index.dump(1) + "\n");
  return report;
}

DracoExportReport streamDraco(const tiles::TileStore& store, std::ostream& out,
                              const DracoOptions& options) {
  out.write(kStreamMagic, sizeof(kStreamMagic));
  auto frame = [&](const std::string& header, const std::string& payload) {
    ByteWriter lengths_and_header;
    lengths_and_header.put(static_cast<std::uint32_t>(header.size())).bytes(header);
    lengths_and_header.put(static_cast<std::uint32_t>(payload.size()));
    out.write(lengths_and_header.str().data(),
              static_cast<std::streamsize>(lengths_and_header.size()));
    out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    out.flush();
    if (!out) throw IoError("the Draco stream could not be written");
  };
  DracoExportReport report = forEachTile(store, options, [&](const DracoTile& t) {
    frame(tileHeader(t, store.options()).dump(), t.bytes);
  });
  frame(json{{"end", true}, {"tiles", report.tiles}, {"crs", store.options().crs.name()}}.dump(),
        "");
  return report;
}

}  // namespace gprmap::exporting
