#include "gprmap/tiles/store_verify.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cfloat>
#include <exception>
#include <filesystem>
#include <set>

#include "store_manifest.h"

namespace gprmap::tiles {
namespace fs = std::filesystem;

namespace {

using detail::kManifest;

/// A problem of our own finding, its line naming the file as the store's readers' errors do.
StoreProblem problemOf(const TileStore& store, const std::string& file, const std::string& what) {
  return {file, fmt::format("{}: {}", (store.folder() / file).string(), what)};
}

/// A descriptor record's position is kept as float offsets from its tile's origin: one on the
/// tile's border may come back a little across it (a few float steps of the tile's size).
bool nearTile(const TilingScheme& tiling, const TileKey& key, const Eigen::Vector3d& position_P) {
  const double slack = std::max(1e-3, 8.0 * FLT_EPSILON * tiling.tile_size_m);
  const Eigen::Vector3d o = tiling.origin(key);
  const double size = tiling.tile_size_m;
  return position_P.x() >= o.x() - slack && position_P.x() <= o.x() + size + slack &&
         position_P.y() >= o.y() - slack && position_P.y() <= o.y() + size + slack;
}

void checkCells(const TileStore& store, const TileInfo& t, StoreVerification& v) {
  std::vector<Cell> cells;
  try {
    cells = store.cellsOfTile(t.key);
  } catch (const std::exception& e) {
    v.problems.push_back({t.file, e.what()});
    return;
  }
  const std::size_t before = v.problems.size();
  if (cells.size() != t.cells)
    v.problems.push_back(
        problemOf(store, t.file,
                  fmt::format("{} occupied cells, the manifest says {}", cells.size(), t.cells)));
  const TilingScheme& tiling = store.options().tiling;
  const auto stray = std::count_if(cells.begin(), cells.end(), [&](const Cell& c) {
    return tiling.tileOf(c.centre_P) != t.key || !tiling.inVerticalRange(c.centre_P.z());
  });
  if (stray > 0)
    v.problems.push_back(problemOf(
        store, t.file,
        fmt::format("{} cell(s) outside tile {} or the store's heights", stray, t.key.name())));
  // Writes find a survey's tiles by the manifest's lists: a tile missing from one would keep
  // the survey's cells through its removal or re-ingest.
  std::vector<std::string> recorded = store.surveysOfTile(t.key), listed = t.surveys;
  std::sort(recorded.begin(), recorded.end());
  std::sort(listed.begin(), listed.end());
  if (recorded != listed)
    v.problems.push_back(
        problemOf(store, t.file,
                  fmt::format("holds cells of survey(s) [{}], the manifest lists [{}]",
                              fmt::join(recorded, ", "), fmt::join(listed, ", "))));
  if (v.problems.size() > before) return;
  ++v.tiles;
  v.cells += cells.size();
}

void checkDescriptors(const TileStore& store, const TileInfo& t,
                      const std::set<std::string>& surveys, StoreVerification& v) {
  if (t.descriptor_file.empty()) return;
  try {
    const std::vector<DescriptorRecord>& records = store.descriptorsOfTile(t.key);
    const std::size_t before = v.problems.size();
    if (records.size() != t.descriptors)
      v.problems.push_back(problemOf(store, t.descriptor_file,
                                     fmt::format("{} descriptor records, the manifest says {}",
                                                 records.size(), t.descriptors)));
    const TilingScheme& tiling = store.options().tiling;
    const auto stray = std::count_if(
        records.begin(), records.end(),
        [&](const DescriptorRecord& r) { return !nearTile(tiling, t.key, r.position_P); });
    if (stray > 0)
      v.problems.push_back(
          problemOf(store, t.descriptor_file,
                    fmt::format("{} descriptor record(s) outside tile {}", stray, t.key.name())));
    // Records of a survey the manifest does not list are never matched, nor removed by a write.
    std::set<std::string> unlisted;
    for (const DescriptorRecord& r : records)
      if (!surveys.count(r.survey)) unlisted.insert(r.survey);
    if (!unlisted.empty())
      v.problems.push_back(problemOf(
          store, t.descriptor_file,
          fmt::format(
              "holds descriptor records of survey(s) [{}], which the manifest does not list",
              fmt::join(unlisted, ", "))));
    if (v.problems.size() == before) v.descriptors += records.size();
  } catch (const std::exception& e) {
    v.problems.push_back({t.descriptor_file, e.what()});
  }
}

}  // namespace

StoreVerification verifyStore(const TileStore& store) {
  StoreVerification v;
  std::set<std::string> surveys;
  for (const SurveyInfo& s : store.surveys()) surveys.insert(s.id);
  for (const TileInfo& t : store.tiles()) {
    for (const std::string& s : t.surveys)
      if (!surveys.count(s))
        v.problems.push_back(
            problemOf(store, kManifest,
                      fmt::format("tile {} names survey '{}', which the manifest does not list",
                                  t.key.name(), s)));
    checkCells(store, t, v);
    checkDescriptors(store, t, surveys, v);
    store.dropCaches();  // one tile at a time in memory
  }
  for (const fs::path& path : store.unnamedFiles()) {
    ++v.unnamed_files;
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (!ec) v.unnamed_bytes += size;
  }
  return v;
}

}  // namespace gprmap::tiles
