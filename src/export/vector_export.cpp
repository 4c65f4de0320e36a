#include "gprmap/export/vector_export.h"

#include <cpl_error.h>
#include <cpl_vsi.h>
#include <fmt/format.h>
#include <gdal.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>

#include "gdal_support.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/replaceable_file.h"

namespace gprmap::exporting {
namespace fs = std::filesystem;
namespace {

/// An open dataset, closed (and flushed) by close() or, after an error, by the destructor.
class Dataset {
 public:
  Dataset(const char* driver_name, const fs::path& path, const fs::path& shown) {
    GDALDriverH driver = GDALGetDriverByName(driver_name);
    if (driver == nullptr) gdalFail(shown, fmt::format("GDAL has no {} driver", driver_name));
    h_ = GDALCreate(driver, path.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
    if (h_ == nullptr) gdalFail(shown, "GDAL cannot create the file");
  }
  ~Dataset() {
    if (h_ != nullptr) GDALClose(h_);
  }
  Dataset(const Dataset&) = delete;
  Dataset& operator=(const Dataset&) = delete;
  GDALDatasetH get() const { return h_; }
  void close() {
    GDALClose(h_);
    h_ = nullptr;
  }

 private:
  GDALDatasetH h_ = nullptr;
};

/// While it lives, `path` is removed should the interrupt watchdog end the process: SQLite's
/// files beside a GeoPackage being written (rollback journal, or write-ahead log and its shared
/// memory where GDAL is set to WAL), which the AtomicFile does not know of.
class RemovedIfInterrupted {
 public:
  explicit RemovedIfInterrupted(fs::path path) : path_(std::move(path)) {
    registerForRemovalOnInterrupt(path_);
  }
  ~RemovedIfInterrupted() { unregisterForRemovalOnInterrupt(path_); }
  RemovedIfInterrupted(const RemovedIfInterrupted&) = delete;
  RemovedIfInterrupted& operator=(const RemovedIfInterrupted&) = delete;

 private:
  fs::path path_;
};

constexpr const char* kRealFields[] = {"length_m",         "depth_min_m",    "depth_max_m",
                                       "confidence",       "extent_along_m", "extent_across_m",
                                       "extent_vertical_m"};

OGRLayerH createLayer(GDALDatasetH ds, const char* name, const SpatialReference& srs,
                      OGRwkbGeometryType type, char** options, const fs::path& shown) {
  OGRLayerH layer = GDALDatasetCreateLayer(ds, name, srs.get(), type, options);
  if (layer == nullptr) gdalFail(shown, fmt::format("cannot create layer {}", name));
  const auto addField = [&](const char* field, OGRFieldType kind) {
    OGRFieldDefnH f = OGR_Fld_Create(field, kind);
    const OGRErr err = OGR_L_CreateField(layer, f, TRUE);
    OGR_Fld_Destroy(f);
    if (err != OGRERR_NONE) gdalFail(shown, fmt::format("cannot create field {}", field));
  };
  addField("object_id", OFTInteger);
  addField("class", OFTString);
  addField("cells", OFTInteger);
  for (const char* f : kRealFields) addField(f, OFTReal);
  return layer;
}

/// A feature's geometry in the file's coordinates: a point, a line, or a line in parts (cut at
/// the antimeridian).
using GeometryParts = std::vector<std::vector<Eigen::Vector3d>>;

OGRGeometryH lineString(const std::vector<Eigen::Vector3d>& points) {
  OGRGeometryH g = OGR_G_CreateGeometry(wkbLineString25D);
  for (const Eigen::Vector3d& p : points) OGR_G_AddPoint(g, p.x(), p.y(), p.z());
  return g;
}

void writeFeature(OGRLayerH layer, const MappedObject& m, const GeometryParts& parts,
                  const fs::path& shown) {
  const std::unique_ptr<void, decltype(&OGR_F_Destroy)> owned(
      OGR_F_Create(OGR_L_GetLayerDefn(layer)), &OGR_F_Destroy);
  OGRFeatureH f = owned.get();
  const auto field = [&](const char* name) { return OGR_F_GetFieldIndex(f, name); };
  OGR_F_SetFieldInteger(f, field("object_id"), m.id);
  OGR_F_SetFieldInteger(f, field("cells"), static_cast<int>(m.cells));
  OGR_F_SetFieldString(f, field("class"), className(m.class_id).c_str());
  const double reals[] = {m.length_m,       m.depth_min_m,     m.depth_max_m,      m.confidence,
                          m.extent_along_m, m.extent_across_m, m.extent_vertical_m};
  for (std::size_t k = 0; k < std::size(kRealFields); ++k)
    OGR_F_SetFieldDouble(f, field(kRealFields[k]), reals[k]);
  OGRGeometryH g = nullptr;
  if (!m.line) {
    const Eigen::Vector3d& p = parts.front().front();
    g = OGR_G_CreateGeometry(wkbPoint25D);
    OGR_G_SetPoint(g, 0, p.x(), p.y(), p.z());
  } else if (parts.size() == 1) {
    g = lineString(parts.front());
  } else {
    g = OGR_G_CreateGeometry(wkbMultiLineString25D);
    for (const auto& part : parts) OGR_G_AddGeometryDirectly(g, lineString(part));
  }
  OGR_F_SetGeometryDirectly(f, g);  // the feature owns it from here
  if (OGR_L_CreateFeature(layer, f) != OGRERR_NONE)
    gdalFail(shown, fmt::format("cannot write object {}", m.id));
}

/// A line of [longitude, latitude, height] vertices cut where it crosses the antimeridian, as
/// RFC 7946 (section 3.1.9) asks: each part ends at 180 or -180 and the next begins on the other
/// side, latitude and height interpolated at the cut. GDAL 3.6 cuts lines itself but gives the
/// cut vertices their latitude as height, so the cut is made here and GDAL leaves it be.
GeometryParts cutAtAntimeridian(const std::vector<Eigen::Vector3d>& line) {
  GeometryParts parts(1);
  const auto append = [&](const Eigen::Vector3d& p) {
    if (parts.back().empty() || parts.back().back() != p) parts.back().push_back(p);
  };
  for (std::size_t k = 0; k < line.size(); ++k) {
    if (k > 0 && std::abs(line[k].x() - line[k - 1].x()) > 180.0) {
      const Eigen::Vector3d& a = line[k - 1];
      const double side = a.x() > 0.0 ? 1.0 : -1.0;  // the antimeridian's longitude on a's side
      const double b_lon = line[k].x() + 360.0 * side;
      const double t = (180.0 * side - a.x()) / (b_lon - a.x());
      const Eigen::Vector3d cut = a + t * (Eigen::Vector3d(b_lon, line[k].y(), line[k].z()) - a);
      append(Eigen::Vector3d(180.0 * side, cut.y(), cut.z()));
      parts.emplace_back();
      append(Eigen::Vector3d(-180.0 * side, cut.y(), cut.z()));
    }
    append(line[k]);
  }
  parts.erase(
      std::remove_if(parts.begin(), parts.end(), [](const auto& part) { return part.size() < 2; }),
      parts.end());
  return parts.empty() ? GeometryParts{line} : parts;
}

std::string lowerExtension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

VectorFormat vectorFormatFromName(const std::string& name) {
  if (name == "geojson") return VectorFormat::kGeoJson;
  if (name == "gpkg") return VectorFormat::kGeoPackage;
  throw ConfigError(fmt::format("unknown vector format '{}' (known: geojson, gpkg)", name));
}

VectorExportReport exportVector(const tiles::TileStore& store, const fs::path& file,
                                VectorFormat format, const MappedObjectOptions& options) {
  const std::string ext = lowerExtension(file);
  if (format == VectorFormat::kGeoJson && ext != ".geojson" && ext != ".json")
    throw ConfigError(fmt::format("{}: a GeoJSON file is named .geojson or .json", file.string()));
  if (format == VectorFormat::kGeoPackage && ext != ".gpkg")
    throw ConfigError(fmt::format("{}: a GeoPackage is named .gpkg", file.string()));
  if (format == VectorFormat::kGeoJson)
    requireReplaceableFile(file, "GeoJSON", [](const std::string& head) {
      return head.find("\"FeatureCollection\"") != std::string::npos;
    });
  else  // a GeoPackage: an SQLite file whose application id is "GPKG"
    requireReplaceableFile(file, "GeoPackage", [](const std::string& head) {
      return head.size() >= 72 && head.compare(0, 16, std::string("SQLite format 3\0", 16)) == 0 &&
             head.compare(68, 4, "GPKG") == 0;
    });
  const std::vector<MappedObject> objects = mappedObjects(store, options);
  const ProjectedCrs& crs = store.options().crs;
  VectorExportReport report;
  for (const MappedObject& m : objects) ++(m.line ? report.lines : report.points);
  const QuietGdal quiet;
  GDALAllRegister();
  if (format == VectorFormat::kGeoJson) {
    // GDAL's GeoJSON writer does not check its writes (a full disk would leave a cut file it
    // calls written): it writes into memory, and the file is written, checked, from there.
    static std::atomic<int> serial{0};
    const std::string memory = fmt::format("/vsimem/gprmap_export_{}_{}.geojson",
                                           reinterpret_cast<std::uintptr_t>(&store), ++serial);
    {
      Dataset ds("GeoJSON", memory, file);
      const SpatialReference wgs84(4326, file);
      const char* layer_options[] = {"RFC7946=YES", "COORDINATE_PRECISION=9", nullptr};
      OGRLayerH layer = createLayer(ds.get(), "mapped_objects", wgs84, wkbUnknown,
                                    const_cast<char**>(layer_options), file);
      for (const MappedObject& m : objects) {
        throwIfInterrupted("export geojson");
        std::vector<Eigen::Vector3d> lon_lat_h;
        for (const Eigen::Vector3d& p : m.vertices_P) {
          const Geodetic g = crs.toGeodetic(p);
          lon_lat_h.emplace_back(g.longitude_deg, g.latitude_deg, g.height_m);
        }
        writeFeature(layer, m, m.line ? cutAtAntimeridian(lon_lat_h) : GeometryParts{lon_lat_h},
                     file);
      }
      ds.close();
    }
    vsi_l_offset length = 0;
    GByte* bytes = VSIGetMemFileBuffer(memory.c_str(), &length, TRUE);  // ours to free
    if (bytes == nullptr) gdalFail(file, "GDAL wrote no GeoJSON");
    const std::string text(reinterpret_cast<const char*>(bytes), static_cast<std::size_t>(length));
    VSIFree(bytes);
    VSIUnlink(memory.c_str());
    writeFileAtomically(file, text);
    return report;
  }
  AtomicFile out(file);
  const RemovedIfInterrupted journal(out.tempPath().string() + "-journal"),
      wal(out.tempPath().string() + "-wal"), shm(out.tempPath().string() + "-shm");
  {
    Dataset ds("GPKG", out.tempPath(), file);
    const SpatialReference projected(crs.epsg(), file);
    OGRLayerH lines =
        createLayer(ds.get(), "utility_lines", projected, wkbLineString25D, nullptr, file);
    OGRLayerH points = createLayer(ds.get(), "objects", projected, wkbPoint25D, nullptr, file);
    if (GDALDatasetStartTransaction(ds.get(), FALSE) != OGRERR_NONE)
      gdalFail(file, "cannot start a transaction");
    for (const MappedObject& m : objects) {
      throwIfInterrupted("export gpkg");
      writeFeature(m.line ? lines : points, m, GeometryParts{m.vertices_P}, file);
    }
    if (GDALDatasetCommitTransaction(ds.get()) != OGRERR_NONE)
      gdalFail(file, "cannot commit the features");
    ds.close();
  }
  // SQLite reports its failed writes; read back as well, so that a file GDAL calls written but
  // that does not hold every object is never put in place.
  {
    GDALDatasetH back = GDALOpenEx(out.tempPath().c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY,
                                   nullptr, nullptr, nullptr);
    if (back == nullptr) gdalFail(file, "the GeoPackage written cannot be read back");
    const auto count = [&](const char* name) {
      OGRLayerH layer = GDALDatasetGetLayerByName(back, name);
      return layer ? OGR_L_GetFeatureCount(layer, TRUE) : GIntBig{-1};
    };
    const bool whole = count("utility_lines") == GIntBig(report.lines) &&
                       count("objects") == GIntBig(report.points);
    GDALClose(back);
    if (!whole) gdalFail(file, "the GeoPackage written does not hold every object");
  }
  out.commit();
  return report;
}

}  // namespace gprmap::exporting
