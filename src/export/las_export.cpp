#include "gprmap/export/las_export.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>

#include "byte_writer.h"
#include "gdal_support.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/replaceable_file.h"
#include "gprmap/core/text.h"
#include "gprmap/core/version.h"

namespace gprmap::exporting {
namespace {

namespace fs = std::filesystem;

// LAS 1.4 R15 sizes.
constexpr std::uint16_t kHeaderSize = 375;
constexpr std::uint8_t kPointFormat = 6;
constexpr std::size_t kFormat6Size = 30;
constexpr std::size_t kExtraBytes = 8;  // confidence, depth_m: float32 each
constexpr std::uint16_t kRecordLength = kFormat6Size + kExtraBytes;
constexpr std::uint16_t kGlobalEncodingWkt = 1u << 4;
constexpr std::uint8_t kExtraBytesFloat = 9;
constexpr int kUserClassCodes = 64;
constexpr std::uint32_t kVlrCount = 3;  // projection, classification lookup, extra bytes

std::string vlr(const std::string& user, std::uint16_t record, const std::string& description,
                const std::string& payload) {
  if (payload.size() > std::numeric_limits<std::uint16_t>::max())
    throw Error(
        fmt::format("LAS record {} of {} bytes exceeds a VLR's 65535", record, payload.size()));
  ByteWriter b;
  b.put<std::uint16_t>(0).text(user, 16).put<std::uint16_t>(record);
  b.put(static_cast<std::uint16_t>(payload.size())).text(description, 32);
  return b.str() + payload;
}

std::string classificationLookup() {
  ByteWriter b;
  for (int code = 0; code < 256; ++code) {
    std::string name;
    const int id = code - kUserClassCodes;
    if (id >= 0 && id < static_cast<int>(classList().size())) name = className(id);
    b.put(static_cast<std::uint8_t>(code)).text(name, 15);
  }
  return b.str();
}

std::string extraBytesDescriptor(const std::string& name, const std::string& description) {
  ByteWriter b;
  b.zeros(2).put(kExtraBytesFloat).put<std::uint8_t>(0).text(name, 32).zeros(4);
  b.zeros(8).zeros(16).zeros(8).zeros(16).zeros(8).zeros(16);  // no_data, min, max: unused
  b.put(0.0).zeros(16).put(0.0).zeros(16);                     // scale, offset: unused
  b.text(description, 32);
  return b.str();
}

/// The coarsest scale of the form {1, 0.5, 0.25} x 10^-k (the steps LAS software expects) that
/// divides `half_cell_m` a whole number of times: 0.01 for 2 cm cells, 0.005 for 3 cm ones.
double coordinateScale(double half_cell_m) {
  for (int k = 0; k <= 9; ++k) {
    for (double m : {1.0, 0.5, 0.25}) {
      const double scale = m * std::pow(10.0, -k);
      const double steps = half_cell_m / scale;
      if (steps >= 1.0 - 1e-9 && std::abs(steps - std::round(steps)) < 1e-6) return scale;
    }
  }
  return half_cell_m;
}

struct Frame {
  Eigen::Vector3d scale, offset;
};

struct Totals {
  std::uint64_t points = 0;
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = -min;
};

std::string header(const Frame& f, const Totals& t, std::uint32_t point_offset,
                   std::uint32_t vlrs) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  ByteWriter b;
  b.text("LASF", 4).put<std::uint16_t>(0).put(kGlobalEncodingWkt).zeros(16);
  b.put<std::uint8_t>(1).put<std::uint8_t>(4);
  b.text("gprmap tile store export", 32).text(std::string("gprmap ") + versionString(), 32);
  b.put(static_cast<std::uint16_t>(utc.tm_yday + 1))
      .put(static_cast<std::uint16_t>(utc.tm_year + 1900));
  b.put(kHeaderSize).put(point_offset).put(vlrs).put(kPointFormat).put(kRecordLength);
  b.put<std::uint32_t>(0).zeros(5 * 4);  // legacy counts: zero for point formats 6-10
  for (int a = 0; a < 3; ++a) b.put(f.scale[a]);
  for (int a = 0; a < 3; ++a) b.put(f.offset[a]);
  for (int a = 0; a < 3; ++a) {
    b.put(t.points ? t.max[a] : 0.0).put(t.points ? t.min[a] : 0.0);
  }
  b.put<std::uint64_t>(0).put<std::uint64_t>(0).put<std::uint32_t>(0);  // waveforms, EVLRs
  b.put(t.points).put(t.points).zeros(14 * 8);  // every point is return 1 of 1
  return b.str();
}

}  // namespace

int lasClassCode(int class_id) {
  if (class_id < 0 || class_id > 255 - kUserClassCodes)
    throw ConfigError(fmt::format("class id {} has no LAS classification code", class_id));
  return kUserClassCodes + class_id;
}

LasExportReport exportLas(const tiles::TileStore& store, const fs::path& file) {
  if (text::toLower(file.extension().string()) != ".las")
    throw ConfigError(fmt::format("{}: a LAS file is named .las", file.string()));
  requireReplaceableFile(file, "LAS",
                         [](const std::string& head) { return head.rfind("LASF", 0) == 0; });
  const tiles::StoreOptions& options = store.options();
  std::string wkt;
  {
    const QuietGdal quiet;
    wkt = SpatialReference(options.crs.epsg(), file).wkt1WithEllipsoidalHeights(file);
  }
  const std::vector<tiles::TileInfo> tiles = store.tiles();
  // Every cell centre, an odd number of half cells from a tile corner (a whole number of cells),
  // is an exact integer at a scale that divides half a cell; the offset is the south-west tile
  // corner.
  Frame frame;
  frame.scale = Eigen::Vector3d::Constant(coordinateScale(0.5 * options.tiling.voxel_size_m));
  frame.offset = Eigen::Vector3d::Zero();
  if (!tiles.empty()) {
    frame.offset.x() = frame.offset.y() = std::numeric_limits<double>::infinity();
    for (const tiles::TileInfo& t : tiles) {
      const Eigen::Vector3d o = options.tiling.origin(t.key);
      frame.offset.x() = std::min(frame.offset.x(), o.x());
      frame.offset.y() = std::min(frame.offset.y(), o.y());
    }
  }
  const std::string vlrs =
      vlr("LASF_Projection", 2112, "OGC WKT of the store's CRS", wkt + '\0') +
      vlr("LASF_Spec", 0, "gprmap classes (64 + class id)", classificationLookup()) +
      vlr("LASF_Spec", 4, "gprmap cell attributes",
          extraBytesDescriptor("confidence", "share of class evidence, 0..1") +
              extraBytesDescriptor("depth_m", "metres below the ground surface"));
  const auto point_offset = static_cast<std::uint32_t>(kHeaderSize + vlrs.size());

  AtomicFile out_file(file);
  std::ofstream out(out_file.tempPath(), std::ios::binary | std::ios::trunc);
  if (!out)
    throw IoError(fmt::format("{}: cannot be written: {}", file.string(), std::strerror(errno)));
  Totals totals;
  out << header(frame, totals, point_offset, kVlrCount) << vlrs;
  const double limit = static_cast<double>(std::numeric_limits<std::int32_t>::max());
  for (const tiles::TileInfo& info : tiles) {
    throwIfInterrupted("export las");
    ByteWriter records;
    for (const tiles::Cell& c : store.cellsOfTile(info.key)) {
      const Eigen::Vector3d q =
          ((c.centre_P - frame.offset).array() / frame.scale.array()).round().matrix();
      if ((q.array().abs() > limit).any()) {
        throw ConfigError(
            fmt::format("{}: the store spans more than LAS's 32-bit coordinates hold at {} m",
                        file.string(), frame.scale.x()));
      }
      const Eigen::Vector3d p = frame.offset + q.cwiseProduct(frame.scale);
      totals.min = totals.min.cwiseMin(p);
      totals.max = totals.max.cwiseMax(p);
      ++totals.points;
      for (int a = 0; a < 3; ++a) records.put(static_cast<std::int32_t>(q[a]));
      const float confidence = std::clamp(c.confidence, 0.0f, 1.0f);
      records.put(static_cast<std::uint16_t>(std::lround(confidence * 65535.0f)));
      records.put<std::uint8_t>(0x11).put<std::uint8_t>(0);  // return 1 of 1; no flags
      records.put(static_cast<std::uint8_t>(lasClassCode(c.class_id))).put<std::uint8_t>(0);
      records.put<std::int16_t>(0).put<std::uint16_t>(0).put(0.0);  // angle, source, GPS time
      records.put(c.confidence).put(c.depth_m);
    }
    out << records.str();
    if (!out)
      throw IoError(fmt::format("{}: write failed: {}", file.string(), std::strerror(errno)));
  }
  out.seekp(0);
  out << header(frame, totals, point_offset, kVlrCount);
  out.close();
  if (!out) throw IoError(fmt::format("{}: write failed: {}", file.string(), std::strerror(errno)));
  out_file.commit();
  return {static_cast<std::size_t>(totals.points),
          point_offset + static_cast<std::size_t>(totals.points) * kRecordLength};
}

}  // namespace gprmap::exporting
