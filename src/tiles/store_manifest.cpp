#include "store_manifest.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/core/text.h"
#include "gprmap/core/version.h"

namespace gprmap::tiles::detail {

using nlohmann::json;

namespace {

json fusionJson(const FusionOptions& f) {
  return {{"hit_log_odds", f.hit_log_odds},
          {"min_log_odds", f.min_log_odds},
          {"max_log_odds", f.max_log_odds},
          {"occupied_log_odds", f.occupied_log_odds}};
}

/// Whether a manifest's file name is one file directly under tiles/, as writers name them: any
/// other spelling would read a file outside the store, or one that the next write takes for a
/// leftover (unnamedFiles) and removes.
bool isTileFileName(const std::string& file) {
  const std::string prefix = std::string(kTileFolder) + "/";
  return file.size() > prefix.size() && file.compare(0, prefix.size(), prefix) == 0 &&
         text::isPlainName(file.substr(prefix.size()));
}

}  // namespace

StoreManifest readStoreManifest(const std::filesystem::path& path) {
  StoreManifest m;
  const json doc = readValidatedJson(path.string(), "tileset.schema.json");
  const std::string name = path.string();
  try {
    m.options.crs = ProjectedCrs::fromEpsg(doc.at("crs").get<std::string>());
    m.options.tiling.tile_size_m = doc.at("tile_size_m");
    m.options.tiling.voxel_size_m = doc.at("voxel_size_m");
    m.options.tiling.z_min_m = doc.at("vertical_range_m").at(0);
    m.options.tiling.z_max_m = doc.at("vertical_range_m").at(1);
    const json& f = doc.at("fusion");
    m.options.fusion.hit_log_odds = f.at("hit_log_odds");
    m.options.fusion.min_log_odds = f.at("min_log_odds");
    m.options.fusion.max_log_odds = f.at("max_log_odds");
    m.options.fusion.occupied_log_odds = f.at("occupied_log_odds");
    m.options.validate();
  } catch (const ConfigError& e) {
    throw FormatError(fmt::format("{}: {}", name, e.what()));
  }
  for (const json& c : doc.at("classes")) {
    const int id = c.at("id");
    if (id >= static_cast<int>(classList().size()) ||
        className(id) != c.at("name").get<std::string>()) {
      throw FormatError(fmt::format("{}: class {} '{}' differs from this gprmap's classes", name,
                                    id, c.at("name").get<std::string>()));
    }
  }
  m.revision = doc.at("revision");
  std::set<std::string> named;  // the tiles' files
  for (const json& t : doc.at("tiles")) {
    TileInfo info;
    info.key = {t.at("key").at(0).get<std::int32_t>(), t.at("key").at(1).get<std::int32_t>()};
    info.file = t.at("file");
    info.version = t.at("version");
    info.cells = t.at("cells");
    info.checksum = t.at("checksum");
    info.surveys = t.at("surveys").get<std::vector<std::string>>();
    if (t.contains("descriptors")) {
      info.descriptor_file = t["descriptors"].at("file");
      info.descriptors = t["descriptors"].at("count");
      info.descriptor_checksum = t["descriptors"].at("checksum");
    }
    if (!m.tiles.emplace(info.key, info).second) {
      throw FormatError(fmt::format("{}: tile {} listed twice", name, info.key.name()));
    }
    for (const std::string* file : {&info.file, &info.descriptor_file}) {
      if (file->empty()) continue;
      if (!isTileFileName(*file))
        throw FormatError(fmt::format("{}: tile {} names '{}', not a file directly under {}/", name,
                                      info.key.name(), *file, kTileFolder));
      if (!named.insert(*file).second)
        throw FormatError(fmt::format("{}: '{}' is named twice", name, *file));
    }
  }
  for (const json& s : doc.at("surveys")) {
    SurveyInfo info{
        s.at("id"),           s.at("source"),       s.value("fingerprint", std::string()),
        s.at("observations"), s.at("ingested_utc"), s.value("descriptor_kind", std::string())};
    if (!m.surveys.emplace(info.id, info).second)
      throw FormatError(fmt::format("{}: survey '{}' listed twice", name, info.id));
  }
  return m;
}

json storeManifestJson(const StoreManifest& m) {
  json classes = json::array();
  for (const ClassInfo& c : classList()) classes.push_back({{"id", c.id}, {"name", c.name}});
  json tile_list = json::array();
  for (const auto& [key, t] : m.tiles) {
    const Eigen::Vector3d o = m.options.tiling.origin(key);
    const double size = m.options.tiling.tile_size_m;
    const Geodetic sw = m.options.crs.toGeodetic({o.x(), o.y(), 0.0});
    const Geodetic ne = m.options.crs.toGeodetic({o.x() + size, o.y() + size, 0.0});
    const Geodetic nw = m.options.crs.toGeodetic({o.x(), o.y() + size, 0.0});
    const Geodetic se = m.options.crs.toGeodetic({o.x() + size, o.y(), 0.0});
    json entry = {{"key", {key.x, key.y}},
                  {"file", t.file},
                  {"version", t.version},
                  {"cells", t.cells},
                  {"checksum", t.checksum},
                  {"bounds_m",
                   {{"min", {o.x(), o.y(), m.options.tiling.z_min_m}},
                    {"max", {o.x() + size, o.y() + size, m.options.tiling.z_max_m}}}},
                  {"bounds_wgs84_deg",
                   {{"west", std::min(sw.longitude_deg, nw.longitude_deg)},
                    {"south", std::min(sw.latitude_deg, se.latitude_deg)},
                    {"east", std::max(se.longitude_deg, ne.longitude_deg)},
                    {"north", std::max(nw.latitude_deg, ne.latitude_deg)}}},
                  {"surveys", t.surveys}};
    if (!t.descriptor_file.empty()) {
      entry["descriptors"] = {{"file", t.descriptor_file},
                              {"count", t.descriptors},
                              {"checksum", t.descriptor_checksum}};
    }
    tile_list.push_back(entry);
  }
  json survey_list = json::array();
  for (const auto& [id, s] : m.surveys) {
    json entry = {{"id", s.id},
                  {"source", s.source},
                  {"observations", s.observations},
                  {"ingested_utc", s.ingested_utc}};
    if (!s.fingerprint.empty()) entry["fingerprint"] = s.fingerprint;
    if (!s.descriptor_kind.empty()) entry["descriptor_kind"] = s.descriptor_kind;
    survey_list.push_back(entry);
  }
  return {{"format", "gprmap tile store"},
          {"format_version", 1},
          {"writer", std::string("gprmap ") + versionString()},
          {"revision", m.revision},
          {"crs", m.options.crs.name()},
          {"tile_size_m", m.options.tiling.tile_size_m},
          {"voxel_size_m", m.options.tiling.voxel_size_m},
          {"vertical_range_m", {m.options.tiling.z_min_m, m.options.tiling.z_max_m}},
          {"heights", "ellipsoidal"},
          {"fusion", fusionJson(m.options.fusion)},
          {"classes", classes},
          {"tiles", tile_list},
          {"surveys", survey_list}};
}

}  // namespace gprmap::tiles::detail
