// Commands on tile stores:
//   gprmap merge A B [-o C] [--replace-survey]   bring B's surveys into A (or into a new store C)
//   gprmap export STORE --format draco|octomap -o DIR [--stream] [--quantization-bits N]
//                 [--speed S] [--octomap-format bt|ot]
//   gprmap export STORE --format geojson|gpkg -o FILE [--link-distance-m L] [--vertex-spacing-m S]
//   gprmap export STORE --format 3dtiles -o DIR
//   gprmap export STORE --format las -o FILE.las
//   gprmap query STORE [--box E0,N0,Z0,E1,N1,Z1 | --box-wgs84 LAT0,LON0,H0,LAT1,LON1,H1]
//                 [--at E,N,Z | --at-wgs84 LAT,LON,H --radius R]
//                 [--class NAME] [--json]     (no filter: a summary of the store)

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/staged_folder.h"
#include "gprmap/core/text.h"
#include "gprmap/export/draco_export.h"
#include "gprmap/export/las_export.h"
#include "gprmap/export/tiles3d_export.h"
#include "gprmap/export/vector_export.h"
#include "gprmap/tiles/octomap_export.h"
#include "gprmap/tiles/tile_store.h"

namespace gprmap::cli {
namespace {

std::vector<double> parseNumbers(const std::string& text, std::size_t n, const std::string& flag) {
  std::vector<double> v;
  for (const std::string& part : splitCommas(text)) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size() || !std::isfinite(v.back())) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw CLI::ValidationError(flag, fmt::format("'{}' is not a number", part));
    }
  }
  if (v.size() != n)
    throw CLI::ValidationError(flag,
                               fmt::format("needs {} comma-separated numbers, got '{}'", n, text));
  return v;
}

// ---- merge ----
struct MergeArgs {
  std::string a, b, out;
  bool replace_survey = false;
};

/// Copies the run reports (STORE/runs/ID, what `gprmap run` wrote) of `from`'s surveys into
/// `into`, replacing a report of the same survey there: they are not part of the store's format,
/// but a merged store should keep them beside the surveys they describe.
/// The copy is made beside the target and renamed onto it, so that a failed copy leaves the
/// earlier report; ids that are not plain names (another tool's store) are left out. A survey of
/// `from` without a report removes the one `into` has: it described an ingest now replaced.
void copyRunReports(const tiles::TileStore& from, const std::filesystem::path& into) {
  namespace fs = std::filesystem;
  for (const tiles::SurveyInfo& s : from.surveys()) {
    if (!text::isPlainName(s.id)) continue;
    const fs::path report = from.folder() / "runs" / s.id;
    const fs::path target = into / "runs" / s.id;
    std::error_code ec;
    if (!fs::is_directory(report, ec)) {
      // None: the one there describes an ingest now replaced (not when B's could not be read).
      std::error_code missing;
      if (!fs::exists(report, missing) && !missing) fs::remove_all(target, ec);
      continue;
    }
    const fs::path partial = into / "runs" / ("." + s.id + ".partial");
    fs::create_directories(target.parent_path(), ec);
    fs::remove_all(partial, ec);
    fs::copy(report, partial, fs::copy_options::recursive, ec);
    if (!ec) {
      fs::remove_all(target, ec);
      fs::rename(partial, target, ec);
    }
    if (ec) {
      std::error_code cleanup;
      fs::remove_all(partial, cleanup);
      throw IoError(fmt::format("{}: cannot copy the run report of survey {}: {}", into.string(),
                                s.id, ec.message()));
    }
  }
}

void runMerge(const MergeArgs& m) {
  tiles::TileStore b = tiles::TileStore::open(m.b);
  tiles::TileStore a = tiles::TileStore::open(m.a);
  std::error_code same_error;
  if (std::filesystem::equivalent(a.folder(), b.folder(), same_error))
    throw ConfigError(fmt::format("{} and {} are the same store: nothing to merge", m.a, m.b));
  a.requireMergeable(b);              // before C is begun
  std::vector<std::string> replaced;  // surveys of A that B's ingest of the same source replaces
  const std::vector<tiles::SurveyInfo> ours = a.surveys();
  for (const tiles::SurveyInfo& s : b.surveys())
    if (std::any_of(ours.begin(), ours.end(),
                    [&](const tiles::SurveyInfo& x) { return x.id == s.id; }))
      replaced.push_back(s.id);
  std::size_t tiles_written = 0;
  if (m.out.empty()) {
    tiles_written = a.merge(b, nullptr, m.replace_survey).tiles_written;
    try {  // the merge is committed: a report that cannot follow is worth a warning, not a failure
      copyRunReports(b, a.folder());
    } catch (const IoError& e) {
      fmt::print(stderr, "gprmap: warning: {}\n", e.what());
    }
  } else {
    // C is built in a staging folder and appears whole, or not at all.
    StagedFolder(m.out, "").write([&](const std::filesystem::path& folder) {
      tiles::TileStore c = tiles::TileStore::create(folder, a.options());
      c.merge(a);
      c.merge(b, nullptr, m.replace_survey);
      // No reader has seen C: the tiles of A that B's replaced are removed now, not kept for
      // the readers of an earlier revision.
      for (const std::filesystem::path& p : c.unnamedFiles()) std::filesystem::remove(p);
      tiles_written = c.tiles().size();
      copyRunReports(a, folder);
      copyRunReports(b, folder);
    });
  }
  fmt::print("merged {} survey(s) of {} into {}: {} tile(s) written{}\n", b.surveys().size(), m.b,
             m.out.empty() ? m.a : m.out, tiles_written,
             replaced.empty()
                 ? ""
                 : fmt::format(" (replacing the earlier ingest of {})", fmt::join(replaced, ", ")));
}

// ---- export ----
struct ExportArgs {
  std::string store, format, out, octomap_format = "bt";
  bool stream = false;
  exporting::DracoOptions draco;
  exporting::MappedObjectOptions objects;
};

void runExport(const ExportArgs& e) {
  const tiles::TileStore store = tiles::TileStore::open(e.store);
  if (e.format == "draco") {
    if (e.stream) {
      std::ios::sync_with_stdio(false);
      const auto r = exporting::streamDraco(store, std::cout, e.draco);
      fmt::print(stderr, "streamed {} tile(s), {} point(s), {} bytes\n", r.tiles, r.points,
                 r.bytes);
      return;
    }
    if (e.out.empty()) throw CLI::ValidationError("-o", "give -o DIR or --stream");
    exporting::DracoExportReport r;
    StagedFolder(e.out, "draco_index.json").write([&](const std::filesystem::path& folder) {
      r = exporting::exportDraco(store, folder, e.draco);
    });
    fmt::print(
        "wrote {} Draco tile(s) to {}: {} point(s), {} bytes (raw float32 / Draco = {:.1f})\n",
        r.tiles, e.out, r.points, r.bytes,
        r.bytes ? static_cast<double>(r.raw_bytes) / static_cast<double>(r.bytes) : 0.0);
    return;
  }
  if (e.stream) throw CLI::ValidationError("--stream", "is for --format draco");
  if (e.format == "geojson" || e.format == "gpkg") {
    if (e.out.empty()) throw CLI::ValidationError("-o", "give -o FILE");
    const auto r =
        exporting::exportVector(store, e.out, exporting::vectorFormatFromName(e.format), e.objects);
    fmt::print("wrote {}: {} utility line(s), {} other object(s)\n", e.out, r.lines, r.points);
    return;
  }
  if (e.format == "las") {
    if (e.out.empty()) throw CLI::ValidationError("-o", "give -o FILE.las");
    const auto r = exporting::exportLas(store, e.out);
    fmt::print("wrote {}: {} point(s), {} bytes (LAS 1.4, point format 6, {})\n", e.out, r.points,
               r.bytes, store.options().crs.name());
    return;
  }
  if (e.out.empty()) throw CLI::ValidationError("-o", "give -o DIR");
  if (e.format == "3dtiles") {
    exporting::Tiles3dExportReport r;
    StagedFolder(e.out, "gprmap_3dtiles.json").write([&](const std::filesystem::path& folder) {
      r = exporting::exportTiles3d(store, folder);
    });
    fmt::print(
        "wrote a 3D Tiles tileset to {}/tileset.json: {} glTF tile(s), {} point(s), {} bytes\n",
        e.out, r.tiles, r.points, r.bytes);
    return;
  }
  tiles::OctomapExportReport r;
  StagedFolder(e.out, "octomap_index.json").write([&](const std::filesystem::path& folder) {
    r = tiles::exportOctomap(
        store, folder,
        e.octomap_format == "ot" ? tiles::OctomapFormat::kFull : tiles::OctomapFormat::kBinary);
  });
  fmt::print("wrote {} OctoMap tree(s) (.{}) to {}: {} cell(s)\n", r.tiles, e.octomap_format, e.out,
             r.cells);
}

// ---- query ----
struct QueryArgs {
  std::string store, box, box_wgs84, at, at_wgs84, cls;
  std::optional<double> radius_m;
  bool json = false;
};

void printSummary(const tiles::TileStore& store, bool as_json) {
  std::map<std::string, std::size_t> per_class;
  for (const tiles::TileInfo& t : store.tiles())
    for (const tiles::Cell& c : store.cellsOfTile(t.key)) ++per_class[className(c.class_id)];
  if (as_json) {
    nlohmann::json surveys = nlohmann::json::array();
    for (const auto& s : store.surveys()) surveys.push_back(s.id);
    fmt::print("{}\n", nlohmann::json{{"crs", store.options().crs.name()},
                                      {"revision", store.revision()},
                                      {"tiles", store.tiles().size()},
                                      {"surveys", surveys},
                                      {"cells_per_class", per_class}}
                           .dump(2));
    return;
  }
  fmt::print("store {} ({}, {} m tiles, {} m cells, revision {}): {} tile(s)\n",
             store.folder().string(), store.options().crs.name(),
             store.options().tiling.tile_size_m, store.options().tiling.voxel_size_m,
             store.revision(), store.tiles().size());
  for (const auto& s : store.surveys())
    fmt::print("  survey {}: {} observation(s), {} from {}\n", s.id, s.observations, s.ingested_utc,
               s.source);
  for (const auto& [name, n] : per_class) fmt::print("  {:6s} {} cell(s)\n", name, n);
}

/// Latitudes of a WGS84 option: a usage error (exit 2) beyond +-90 degrees, which no place has;
/// within them, the store's CRS says what it covers.
void requireLatitudes(std::initializer_list<double> latitudes, const char* flag) {
  for (const double lat : latitudes)
    if (!(lat >= -90.0 && lat <= 90.0))
      throw CLI::ValidationError(flag,
                                 fmt::format("latitude {:g} is not in [-90, 90] degrees", lat));
}

void runQuery(const QueryArgs& q) {
  const tiles::TileStore store = tiles::TileStore::open(q.store);
  const bool spatial =
      !q.box.empty() || !q.box_wgs84.empty() || !q.at.empty() || !q.at_wgs84.empty();
  if (q.radius_m && q.at.empty() && q.at_wgs84.empty())
    throw CLI::ValidationError("--radius", "needs --at or --at-wgs84 (the radius is around it)");
  if (!spatial && q.cls.empty()) {
    printSummary(store, q.json);
    return;
  }
  std::vector<tiles::Cell> cells;
  if (!q.box.empty()) {
    const auto v = parseNumbers(q.box, 6, "--box");
    cells = store.cellsInBox(Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5]));
  } else if (!q.box_wgs84.empty()) {
    const auto v = parseNumbers(q.box_wgs84, 6, "--box-wgs84");
    requireLatitudes({v[0], v[3]}, "--box-wgs84");
    inStoreCrs("--box-wgs84", q.box_wgs84, q.store, [&] {
      cells = store.cellsInBox(Geodetic{v[0], v[1], v[2]}, Geodetic{v[3], v[4], v[5]});
    });
  } else if (!q.at.empty() || !q.at_wgs84.empty()) {
    if (!q.radius_m)
      throw CLI::ValidationError(q.at.empty() ? "--at-wgs84" : "--at", "needs --radius");
    if (!q.at.empty()) {
      const auto v = parseNumbers(q.at, 3, "--at");
      cells = store.cellsInRadius(Eigen::Vector3d(v[0], v[1], v[2]), *q.radius_m);
    } else {
      const auto v = parseNumbers(q.at_wgs84, 3, "--at-wgs84");
      requireLatitudes({v[0]}, "--at-wgs84");
      inStoreCrs("--at-wgs84", q.at_wgs84, q.store, [&] {
        cells = store.cellsInRadius(Geodetic{v[0], v[1], v[2]}, *q.radius_m);
      });
    }
  } else {
    cells = store.cellsOfClass(classId(q.cls));
  }
  if (spatial && !q.cls.empty()) {
    const int id = classId(q.cls);
    cells.erase(std::remove_if(cells.begin(), cells.end(),
                               [&](const tiles::Cell& c) { return c.class_id != id; }),
                cells.end());
  }
  nlohmann::json list = nlohmann::json::array();
  for (const tiles::Cell& c : cells) {
    const Geodetic g = store.options().crs.toGeodetic(c.centre_P);
    list.push_back({{"tile", {c.tile.x, c.tile.y}},
                    {"cell", {c.index.i, c.index.j, c.index.k}},
                    {"position_m", {c.centre_P.x(), c.centre_P.y(), c.centre_P.z()}},
                    {"latitude_deg", g.latitude_deg},
                    {"longitude_deg", g.longitude_deg},
                    {"class", className(c.class_id)},
                    {"confidence", c.confidence},
                    {"occupancy_log_odds", c.log_odds},
                    {"depth_m", c.depth_m}});
  }
  if (q.json) {
    fmt::print("{}\n", list.dump(2));
    return;
  }
  fmt::print("{} cell(s)\n", cells.size());
  for (const tiles::Cell& c : cells) {
    fmt::print("  {:.3f} {:.3f} {:.3f}  {:6s} conf {:.2f}  depth {:.3f} m\n", c.centre_P.x(),
               c.centre_P.y(), c.centre_P.z(), className(c.class_id), c.confidence, c.depth_m);
  }
}

}  // namespace

void registerStoreCommands(CLI::App& app) {
  auto m = std::make_shared<MergeArgs>();
  CLI::App* merge = app.add_subcommand(
      "merge", "Merge the surveys of tile store B into A (or into a new store C)");
  merge->add_option("a", m->a, "store A (receives B's surveys unless -o is given)")->required();
  merge->add_option("b", m->b, "store B")->required();
  merge->add_option("-o,--output", m->out, "new store C = A + B (A and B stay as they are)");
  merge->add_flag("--replace-survey", m->replace_survey,
                  "B's survey takes the place of A's of the same id from another source (by "
                  "default refused)");
  merge->callback([m] { runMerge(*m); });

  auto e = std::make_shared<ExportArgs>();
  CLI::App* exp =
      app.add_subcommand("export",
                         "Export a tile store: Draco point tiles, OctoMap trees, 3D Tiles for web "
                         "viewers, a LAS point cloud, or its objects as GeoJSON or a GeoPackage");
  exp->add_option("store", e->store, "tile store folder")->required();
  exp->add_option("--format", e->format,
                  "draco, octomap, 3dtiles (folders of tiles: Draco point clouds, OctoMap trees, "
                  "a 3D Tiles 1.1 tileset of glTF points), las (one LAS 1.4 file of the cells), "
                  "geojson (WGS84) or gpkg (the store's CRS): utility lines and objects")
      ->required()
      ->check(CLI::IsMember({"draco", "octomap", "3dtiles", "las", "geojson", "gpkg"}));
  exp->add_option("-o,--output", e->out,
                  "output folder (draco, octomap, 3dtiles) or file (las, geojson, gpkg)");
  exp->add_flag("--stream", e->stream,
                "Draco: write the length-prefixed stream to standard output");
  exp->add_option("--quantization-bits", e->draco.position_quantization_bits, "Draco position bits")
      ->check(CLI::Range(1, 30))
      ->capture_default_str();
  exp->add_option("--speed", e->draco.speed, "Draco speed: 0 smallest .. 10 fastest")
      ->check(CLI::Range(0, 10))
      ->capture_default_str();
  exp->add_option("--octomap-format", e->octomap_format, "bt (occupancy) or ot (full tree)")
      ->check(CLI::IsMember({"bt", "ot"}))
      ->capture_default_str();
  exp->add_option("--link-distance-m", e->objects.link_distance_m,
                  "geojson, gpkg: cells of a class this close form one object")
      ->check(numberIn(1e-3, 10.0))
      ->capture_default_str();
  exp->add_option("--vertex-spacing-m", e->objects.vertex_spacing_m,
                  "geojson, gpkg: between a utility line's vertices")
      ->check(numberIn(1e-3, 1000.0))
      ->capture_default_str();
  exp->callback([e] { runExport(*e); });

  auto q = std::make_shared<QueryArgs>();
  CLI::App* query =
      app.add_subcommand("query", "Cells of a tile store in a box, near a position or of a class");
  query->add_option("store", q->store, "tile store folder")->required();
  CLI::Option* box =
      query->add_option("--box", q->box, "E0,N0,Z0,E1,N1,Z1 in the store's CRS [m] (any corners)");
  CLI::Option* box_wgs84 = query->add_option("--box-wgs84", q->box_wgs84,
                                             "LAT0,LON0,H0,LAT1,LON1,H1 (degrees, ellipsoidal m)");
  CLI::Option* at =
      query->add_option("--at", q->at, "E,N,Z in the store's CRS [m] (with --radius)");
  CLI::Option* at_wgs84 = query->add_option("--at-wgs84", q->at_wgs84,
                                            "LAT,LON,H (degrees, ellipsoidal m; with --radius)");
  // One place to search at a time.
  box->excludes(box_wgs84)->excludes(at)->excludes(at_wgs84);
  box_wgs84->excludes(at)->excludes(at_wgs84);
  at->excludes(at_wgs84);
  query->add_option("--radius", q->radius_m, "search radius [m]")->check(kPositiveNumber);
  query->add_option("--class", q->cls, "only cells of this class (pipe, cable, stone, ...)")
      ->check(CLI::Validator(
          [](std::string& name) -> std::string {
            std::string known;
            for (const ClassInfo& c : classList()) {
              if (c.name == name) return {};
              known += (known.empty() ? "" : ", ") + c.name;
            }
            return "unknown class '" + name + "' (known: " + known + ")";
          },
          "CLASS"));
  query->add_flag("--json", q->json, "print JSON");
  query->callback([q] { runQuery(*q); });
}

}  // namespace gprmap::cli
