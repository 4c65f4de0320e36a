#include "gprmap/tiles/tile_store.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "descriptor_file.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/file_checksum.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/logging.h"
#include "store_files.h"
#include "store_manifest.h"
#include "tile_content.h"
#include "tile_vdb.h"

namespace gprmap::tiles {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

using detail::kManifest;
using detail::kTileFolder;

/// `p` with its x moved into the tile's x range, so that a query reaching far beyond the tile
/// (a radius of 1e9 m) asks for the tile's own cells rather than an index past int32.
Eigen::Vector3d withinTileX(const TilingScheme& tiling, const TileKey& key, Eigen::Vector3d p) {
  const double x0 = tiling.origin(key).x();
  p.x() = std::clamp(p.x(), x0 - tiling.tile_size_m, x0 + 2 * tiling.tile_size_m);
  return p;
}

/// How long a superseded tile version stays for readers that opened the store before the commit
/// that replaced it (tiles/README.md): longer than any export, query or merge takes.
constexpr std::chrono::minutes kSupersededGrace{10};

/// Drops the records of one survey; returns how many there were.
std::size_t eraseSurveyRecords(std::vector<DescriptorRecord>& records, const std::string& survey) {
  const auto end = std::remove_if(records.begin(), records.end(),
                                  [&](const DescriptorRecord& r) { return r.survey == survey; });
  const auto n = static_cast<std::size_t>(records.end() - end);
  records.erase(end, records.end());
  return n;
}

std::string utcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// Whether two recorded sources are one (the same text, or one folder under two names: a trailing
/// slash, a link, a mount); an empty source is never the same as another.
bool sameSource(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  if (a == b) return true;
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

/// Whether both fingerprints are known, so that they, not the paths, say whether `source` holds
/// `stored`'s data.
bool fingerprintsKnown(const SurveyInfo& stored, const SurveySource& source) {
  return !stored.fingerprint.empty() && !source.fingerprint.empty();
}

/// Whether `source` holds the data survey `stored` was ingested from: the same fingerprint (any
/// path) where both are known, else the same path.
bool sameData(const SurveyInfo& stored, const SurveySource& source) {
  return fingerprintsKnown(stored, source) ? stored.fingerprint == source.fingerprint
                                           : sameSource(stored.source, source.path);
}

/// Warns where `surveys` hold `source`'s data under an id other than `survey_id`: the same data
/// fused twice counts its evidence twice. Without fingerprints the same path is taken for the same
/// data (a folder refilled with new data, as a card's mount is, is then warned about too).
void warnIfDataUnderAnotherId(const std::map<std::string, SurveyInfo>& surveys,
                              const std::string& survey_id, const SurveySource& source,
                              const fs::path& folder) {
  for (const auto& [id, s] : surveys) {
    if (id == survey_id || !sameData(s, source)) continue;
    if (fingerprintsKnown(s, source)) {
      log::warn(
          "{}: {} holds the same data as survey '{}' (from {}): its evidence now counts twice "
          "(gprmap remove {} --survey {})",
          folder.string(), source.path, id, s.source, folder.string(), id);
    } else {
      log::warn(
          "{}: {} is also in the store as survey '{}': if it holds the same data, its evidence now "
          "counts twice (gprmap remove {} --survey {})",
          folder.string(), source.path, id, folder.string(), id);
    }
  }
}

}  // namespace

void FusionOptions::validate() const {
  if (!(hit_log_odds > 0.0)) throw ConfigError("hit log-odds must be > 0");
  if (!(min_log_odds < occupied_log_odds && occupied_log_odds < max_log_odds)) {
    throw ConfigError(fmt::format("log-odds must satisfy min {} < occupied {} < max {}",
                                  min_log_odds, occupied_log_odds, max_log_odds));
  }
}

void StoreOptions::validate() const {
  tiling.validate();
  fusion.validate();
}

struct TileStore::Impl : detail::StoreManifest {
  fs::path folder;
  mutable std::map<TileKey, detail::TileContent> content_cache;
  mutable std::map<TileKey, std::vector<DescriptorRecord>> descriptor_cache;
  mutable std::map<TileKey, std::vector<Cell>> fused_cache;  ///< sorted by cell index

  fs::path manifestPath() const { return folder / kManifest; }

  // ---- manifest ----
  void readManifest() {
    const fs::path path = manifestPath();
    if (!fs::exists(path))
      throw IoError(fmt::format("{}: no tile store here (no {})", folder.string(), kManifest));
    static_cast<detail::StoreManifest&>(*this) = detail::readStoreManifest(path);
  }

  // ---- tiles ----
  const detail::TileContent& content(const TileKey& key) const {
    auto cached = content_cache.find(key);
    if (cached != content_cache.end()) return cached->second;
    detail::TileContent c;
    c.key = key;
    const auto it = tiles.find(key);
    if (it != tiles.end()) {
      const fs::path path = folder / it->second.file;
      if (!fs::exists(path)) {
        throw FormatError(
            fmt::format("{}: tile {} is missing: {}", path.string(), key.name(), missingReason()));
      }
      if (fileChecksum(path) != it->second.checksum) {
        throw FormatError(fmt::format("{}: tile file is corrupted (checksum differs from {})",
                                      path.string(), manifestPath().string()));
      }
      c = detail::readTileVdb(path, options, key);
    }
    return content_cache.emplace(key, std::move(c)).first->second;
  }

  /// The fused, occupied cells of a tile, sorted by (i, j, k); empty for a tile not in the store.
  const std::vector<Cell>& fused(const TileKey& key) const {
    auto cached = fused_cache.find(key);
    if (cached != fused_cache.end()) return cached->second;
    std::vector<Cell> cells;
    if (tiles.count(key)) cells = detail::fusedCells(content(key), options.tiling, options.fusion);
    return fused_cache.emplace(key, std::move(cells)).first->second;
  }

  /// The cells of a tile whose index i lies in [i_min, i_max] (a slab of the sorted list), passed
  /// to `visit`.
  template <typename Visit>
  void forCellsInSlab(const TileKey& key, std::int32_t i_min, std::int32_t i_max,
                      Visit visit) const {
    const std::vector<Cell>& cells = fused(key);
    auto it = std::lower_bound(cells.begin(), cells.end(), i_min,
                               [](const Cell& c, std::int32_t i) { return c.index.i < i; });
    for (; it != cells.end() && it->index.i <= i_max; ++it) visit(*it);
  }

  const std::vector<DescriptorRecord>& descriptors(const TileKey& key) const {
    auto cached = descriptor_cache.find(key);
    if (cached != descriptor_cache.end()) return cached->second;
    std::vector<DescriptorRecord> records;
    const auto it = tiles.find(key);
    if (it != tiles.end() && !it->second.descriptor_file.empty()) {
      const fs::path path = folder / it->second.descriptor_file;
      if (!fs::exists(path))
        throw FormatError(
            fmt::format("{}: descriptor file is missing: {}", path.string(), missingReason()));
      if (fileChecksum(path) != it->second.descriptor_checksum)
        throw FormatError(fmt::format("{}: descriptor file is corrupted", path.string()));
      records = detail::readDescriptorFile(path, options.tiling.origin(key));
      for (DescriptorRecord& r : records) {
        const auto s = surveys.find(r.survey);
        if (s != surveys.end()) r.kind = s->second.descriptor_kind;
      }
    }
    return descriptor_cache.emplace(key, std::move(records)).first->second;
  }

  /// Files under tiles/ that the manifest does not name and that were last touched more than
  /// kSupersededGrace ago: versions a commit superseded (touched then, so that readers that opened
  /// the store before it can still read them), and leftovers of a writer that died.
  void removeLeftovers() const {
    const auto now = fs::file_time_type::clock::now();
    for (const fs::path& path : unnamedFiles()) {
      std::error_code ec;
      const auto touched = fs::last_write_time(path, ec);
      if (ec || now - touched > kSupersededGrace) fs::remove(path, ec);
    }
  }

  /// Files under tiles/ that the manifest does not name.
  std::vector<fs::path> unnamedFiles() const {
    std::vector<fs::path> out;
    const fs::path dir = folder / kTileFolder;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return out;
    std::set<std::string> named;
    for (const auto& [key, t] : tiles) {
      named.insert(t.file);
      if (!t.descriptor_file.empty()) named.insert(t.descriptor_file);
    }
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string rel = std::string(kTileFolder) + "/" + it->path().filename().string();
      if (!named.count(rel)) out.push_back(it->path());
    }
    return out;
  }

  /// The revision the manifest on disk has now (nullopt if it cannot be read).
  std::optional<std::int64_t> revisionOnDisk() const {
    try {
      std::ifstream in(manifestPath());
      return json::parse(in).at("revision").get<std::int64_t>();
    } catch (...) {
      return std::nullopt;
    }
  }

  /// Why a file the manifest names is not there: the store was rewritten since this object read
  /// its manifest (and the file has been removed since), or it is damaged.
  std::string missingReason() const {
    const std::optional<std::int64_t> now = revisionOnDisk();
    if (now && *now != revision)
      return fmt::format(
          "the store was rewritten since it was opened (revision {}, now {}): open it again",
          revision, *now);
    return "the store is damaged";
  }

  /// A pending write: new contents and descriptor lists of some tiles, and the survey records.
  struct Change {
    std::map<TileKey, detail::TileContent> contents;
    std::map<TileKey, std::vector<DescriptorRecord>> descriptors;
    std::map<std::string, std::optional<SurveyInfo>> surveys;  ///< nullopt: remove
  };

  /// Writes the changed tiles as new files, then the manifest, then removes what they replace.
  IngestReport commit(Change& change, Progress* progress) {
    IngestReport report;
    const std::int64_t next = revision + 1;
    std::map<TileKey, TileInfo> new_tiles = tiles;
    std::vector<fs::path> written, superseded;
    std::set<TileKey> keys;
    for (const auto& [k, c] : change.contents) keys.insert(k);
    for (const auto& [k, d] : change.descriptors) keys.insert(k);
    fs::create_directories(folder / kTileFolder);
    try {
      for (const TileKey& key : keys) {
        if (progress)
          progress->checkCancelled();
        else
          throwIfInterrupted(folder.string());
        const detail::TileContent& c =
            change.contents.count(key) ? change.contents.at(key) : content(key);
        const std::vector<DescriptorRecord>& d =
            change.descriptors.count(key) ? change.descriptors.at(key) : descriptors(key);
        const auto old = tiles.find(key);
        if (old != tiles.end()) {
          if (change.contents.count(key)) superseded.push_back(folder / old->second.file);
          if (change.descriptors.count(key) && !old->second.descriptor_file.empty()) {
            superseded.push_back(folder / old->second.descriptor_file);
          }
        }
        if (c.empty() && d.empty()) {
          if (old != tiles.end()) {
            superseded.push_back(folder / old->second.file);
            if (!old->second.descriptor_file.empty())
              superseded.push_back(folder / old->second.descriptor_file);
            new_tiles.erase(key);
            ++report.tiles_removed;
          }
          continue;
        }
        TileInfo info = old != tiles.end() ? old->second : TileInfo{};
        info.key = key;
        if (change.contents.count(key) || old == tiles.end()) {
          info.file = fmt::format("{}/{}.v{}.vdb", kTileFolder, key.name(), next);
          const fs::path path = folder / info.file;
          written.push_back(path);
          info.cells = detail::writeTileVdb(c, options, path);
          info.version = next;
          info.checksum = fileChecksum(path);
          info.surveys = c.surveysWithCells();
          ++report.tiles_written;
        }
        if (change.descriptors.count(key)) {
          if (d.empty()) {
            info.descriptor_file.clear();
            info.descriptors = 0;
            info.descriptor_checksum.clear();
          } else {
            info.descriptor_file = fmt::format("{}/{}.v{}.desc", kTileFolder, key.name(), next);
            const fs::path path = folder / info.descriptor_file;
            written.push_back(path);
            detail::writeDescriptorFile(d, options.tiling.origin(key), path);
            info.descriptors = d.size();
            info.descriptor_checksum = fileChecksum(path);
          }
        }
        new_tiles[key] = info;
        if (progress) progress->advance();
      }
      std::map<TileKey, TileInfo> old_tiles = std::move(tiles);
      std::map<std::string, SurveyInfo> old_surveys = surveys;
      tiles = std::move(new_tiles);
      for (const auto& [id, s] : change.surveys) {
        if (s)
          surveys[id] = *s;
        else
          surveys.erase(id);
      }
      revision = next;
      try {
        writeFileAtomically(manifestPath(), detail::storeManifestJson(*this).dump(1) + "\n");
      } catch (...) {
        tiles = std::move(old_tiles);
        surveys = std::move(old_surveys);
        revision = next - 1;
        throw;
      }
    } catch (...) {
      for (const fs::path& p : written) {
        std::error_code ec;
        fs::remove(p, ec);
      }
      throw;
    }
    for (auto& [k, c] : change.contents) {
      fused_cache.erase(k);
      content_cache[k] = std::move(c);
    }
    for (auto& [k, d] : change.descriptors) descriptor_cache[k] = std::move(d);
    // Superseded versions stay for readers that opened the store before this commit; a later
    // writer removes them once kSupersededGrace has passed (removeLeftovers).
    for (const fs::path& p : superseded) {
      std::error_code ec;
      fs::last_write_time(p, fs::file_time_type::clock::now(), ec);
    }
    return report;
  }

  /// Adds a survey's records to the pending change, each in the tile that holds its position
  /// (the survey's old records must already be gone from the change's descriptor lists).
  void addDescriptors(Change& change, const std::string& survey_id,
                      const SurveyDescriptors& d) const {
    for (const DescriptorRecord& r : d.records) {
      if (!r.position_P.allFinite()) throw ConfigError("descriptor position is not finite");
      if (!std::all_of(r.vector.begin(), r.vector.end(), [](float v) { return std::isfinite(v); }))
        throw ConfigError(
            fmt::format("the descriptor of line {} trace {} holds a value that is not finite",
                        r.line, r.trace));
      const TileKey key = options.tiling.tileOf(r.position_P);
      auto it = change.descriptors.find(key);
      if (it == change.descriptors.end())
        it = change.descriptors.emplace(key, descriptors(key)).first;
      DescriptorRecord copy = r;
      copy.survey = survey_id;
      copy.kind = d.kind;
      it->second.push_back(std::move(copy));
    }
  }

  /// Tiles that hold a contribution or descriptors of a survey.
  std::vector<TileKey> tilesOfSurvey(const std::string& id) const {
    std::vector<TileKey> out;
    for (const auto& [key, t] : tiles) {
      bool has = std::find(t.surveys.begin(), t.surveys.end(), id) != t.surveys.end();
      if (!has && !t.descriptor_file.empty()) {
        for (const DescriptorRecord& r : descriptors(key))
          if (r.survey == id) {
            has = true;
            break;
          }
      }
      if (has) out.push_back(key);
    }
    return out;
  }

  void clearCaches() const {
    content_cache.clear();
    descriptor_cache.clear();
    fused_cache.clear();
  }

  /// Takes the writer's lock and re-reads the manifest, which another writer may have changed
  /// since this store was opened.
  std::unique_ptr<detail::StoreLock> beginWrite() {
    auto lock = std::make_unique<detail::StoreLock>(folder);
    readManifest();
    clearCaches();
    removeLeftovers();
    return lock;
  }
};

TileStore::TileStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TileStore::~TileStore() = default;
TileStore::TileStore(TileStore&&) noexcept = default;
TileStore& TileStore::operator=(TileStore&&) noexcept = default;

TileStore TileStore::create(const fs::path& folder, const StoreOptions& options) {
  options.validate();
  if (fs::exists(folder / kManifest)) {
    throw ConfigError(fmt::format("{}: a tile store exists here already", folder.string()));
  }
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec)
    throw IoError(
        fmt::format("{}: cannot create the store folder: {}", folder.string(), ec.message()));
  auto impl = std::make_unique<Impl>();
  impl->folder = folder;
  impl->options = options;
  detail::StoreLock lock(folder);
  if (fs::exists(folder / kManifest)) {
    throw ConfigError(fmt::format("{}: a tile store exists here already", folder.string()));
  }
  writeFileAtomically(impl->manifestPath(), detail::storeManifestJson(*impl).dump(1) + "\n");
  return TileStore(std::move(impl));
}

TileStore TileStore::open(const fs::path& folder) {
  auto impl = std::make_unique<Impl>();
  impl->folder = folder;
  impl->readManifest();
  return TileStore(std::move(impl));
}

TileStore TileStore::openOrCreate(const fs::path& folder, const StoreOptions& options) {
  if (!fs::exists(folder / kManifest)) return create(folder, options);
  TileStore store = open(folder);
  if (store.options().crs != options.crs || !(store.options().tiling == options.tiling)) {
    throw ConfigError(fmt::format(
        "{}: the store is {} with {} m tiles of {} m cells; asked for {} with {} m tiles of {} m",
        folder.string(), store.options().crs.name(), store.options().tiling.tile_size_m,
        store.options().tiling.voxel_size_m, options.crs.name(), options.tiling.tile_size_m,
        options.tiling.voxel_size_m));
  }
  return store;
}

const fs::path& TileStore::folder() const { return impl_->folder; }
const StoreOptions& TileStore::options() const { return impl_->options; }
std::int64_t TileStore::revision() const { return impl_->revision; }

std::vector<TileInfo> TileStore::tiles() const {
  std::vector<TileInfo> out;
  for (const auto& [k, t] : impl_->tiles) out.push_back(t);
  return out;
}

std::vector<SurveyInfo> TileStore::surveys() const {
  std::vector<SurveyInfo> out;
  for (const auto& [k, s] : impl_->surveys) out.push_back(s);
  return out;
}

IngestReport TileStore::ingest(const std::string& survey_id, const SurveySource& source,
                               const std::vector<Observation>& observations, Progress* progress,
                               const SurveyDescriptors* descriptors, bool replace_other_source) {
  if (survey_id.empty()) throw ConfigError("a survey needs a non-empty id");
  const auto lock = impl_->beginWrite();
  requireSameSource(survey_id, source, replace_other_source);
  warnIfDataUnderAnotherId(impl_->surveys, survey_id, source, impl_->folder);
  const StoreOptions& o = impl_->options;
  Impl::Change change;
  IngestReport counts;
  counts.replaced = impl_->surveys.count(survey_id) > 0;
  for (const TileKey& key : impl_->tilesOfSurvey(survey_id)) {
    detail::TileContent c = impl_->content(key);
    c.surveys.erase(survey_id);
    change.contents[key] = std::move(c);
    std::vector<DescriptorRecord> d = impl_->descriptors(key);
    if (eraseSurveyRecords(d, survey_id) > 0) change.descriptors[key] = std::move(d);
  }
  for (const Observation& obs : observations) {
    if (!obs.position_P.allFinite() || !o.tiling.inVerticalRange(obs.position_P.z())) {
      ++counts.outside_vertical_range;
      continue;
    }
    if (obs.class_id < 0 || obs.class_id >= static_cast<int>(classList().size())) {
      throw ConfigError(fmt::format("survey {}: class id {} is not in schemas/classes.json",
                                    survey_id, obs.class_id));
    }
    const TileKey key = o.tiling.tileOf(obs.position_P);
    auto it = change.contents.find(key);
    if (it == change.contents.end()) it = change.contents.emplace(key, impl_->content(key)).first;
    detail::addObservation(it->second.surveys[survey_id], o.tiling.cellOf(key, obs.position_P), obs,
                           o.fusion);
    ++counts.observations;
  }
  SurveyInfo info;
  info.id = survey_id;
  info.source = source.path;
  info.fingerprint = source.fingerprint;
  info.observations = counts.observations;
  info.ingested_utc = utcNow();  // its old descriptors went with the old contribution
  if (descriptors) {
    impl_->addDescriptors(change, survey_id, *descriptors);
    if (!descriptors->records.empty()) info.descriptor_kind = descriptors->kind;
  }
  change.surveys[survey_id] = info;
  IngestReport report = impl_->commit(change, progress);
  report.observations = counts.observations;
  report.outside_vertical_range = counts.outside_vertical_range;
  report.replaced = counts.replaced;
  return report;
}

void TileStore::requireSameSource(const std::string& survey_id, const SurveySource& source,
                                  bool replace_other_source) const {
  const auto it = impl_->surveys.find(survey_id);
  if (replace_other_source || it == impl_->surveys.end() || it->second.source.empty() ||
      source.path.empty())
    return;
  if (sameData(it->second, source)) return;        // with fingerprints, wherever the data now lies
  if (sameSource(it->second.source, source.path))  // so the fingerprints differ
    throw ConfigError(fmt::format(
        "{}: {} holds other data than when it was ingested as survey '{}' (a folder refilled, "
        "or its files changed): another survey under the same id (give it its own id, or "
        "replace the earlier one on purpose: --replace-survey)",
        impl_->folder.string(), source.path, survey_id));
  throw ConfigError(fmt::format(
      "{}: survey '{}' in the store came from {}; {} is another survey under the same id (give it "
      "its own id, or replace the earlier one on purpose: --replace-survey)",
      impl_->folder.string(), survey_id, it->second.source, source.path));
}

bool TileStore::removeSurvey(const std::string& survey_id) {
  const auto lock = impl_->beginWrite();
  if (!impl_->surveys.count(survey_id)) return false;
  Impl::Change change;
  for (const TileKey& key : impl_->tilesOfSurvey(survey_id)) {
    detail::TileContent c = impl_->content(key);
    c.surveys.erase(survey_id);
    change.contents[key] = std::move(c);
    std::vector<DescriptorRecord> d = impl_->descriptors(key);
    eraseSurveyRecords(d, survey_id);
    change.descriptors[key] = std::move(d);
  }
  change.surveys[survey_id] = std::nullopt;
  impl_->commit(change, nullptr);
  return true;
}

void TileStore::requireMergeable(const TileStore& other) const {
  const StoreOptions& o = impl_->options;
  const StoreOptions& theirs = other.options();
  const auto describe = [](const StoreOptions& s) {
    return fmt::format("{}, {} m tiles of {} m cells, heights {} to {} m", s.crs.name(),
                       s.tiling.tile_size_m, s.tiling.voxel_size_m, s.tiling.z_min_m,
                       s.tiling.z_max_m);
  };
  if (theirs.crs != o.crs || !(theirs.tiling == o.tiling)) {
    throw ConfigError(fmt::format("{} ({}) and {} ({}) cannot be merged", other.folder().string(),
                                  describe(theirs), impl_->folder.string(), describe(o)));
  }
  // Contributions were clamped by their own store's settings: merging them equals ingesting the
  // surveys here only under the same ones.
  if (!(theirs.fusion == o.fusion)) {
    throw ConfigError(fmt::format("{} and {} cannot be merged: their fusion settings differ",
                                  other.folder().string(), impl_->folder.string()));
  }
}

IngestReport TileStore::merge(const TileStore& other, Progress* progress,
                              bool replace_other_source) {
  requireMergeable(other);
  const auto lock = impl_->beginWrite();
  for (const SurveyInfo& s : other.surveys()) {
    requireSameSource(s.id, {s.source, s.fingerprint}, replace_other_source);
    warnIfDataUnderAnotherId(impl_->surveys, s.id, {s.source, s.fingerprint}, impl_->folder);
  }
  Impl::Change change;
  IngestReport counts;
  auto contentFor = [&](const TileKey& key) -> detail::TileContent& {
    auto it = change.contents.find(key);
    if (it == change.contents.end()) it = change.contents.emplace(key, impl_->content(key)).first;
    return it->second;
  };
  auto descriptorsFor = [&](const TileKey& key) -> std::vector<DescriptorRecord>& {
    auto it = change.descriptors.find(key);
    if (it == change.descriptors.end())
      it = change.descriptors.emplace(key, impl_->descriptors(key)).first;
    return it->second;
  };
  for (const SurveyInfo& s : other.surveys()) {
    if (impl_->surveys.count(s.id)) counts.replaced = true;
    for (const TileKey& key : impl_->tilesOfSurvey(s.id)) {
      contentFor(key).surveys.erase(s.id);
      eraseSurveyRecords(descriptorsFor(key), s.id);
    }
    change.surveys[s.id] = s;
    counts.observations += s.observations;
  }
  for (const auto& [key, info] : other.impl_->tiles) {
    throwIfInterrupted(impl_->folder.string());
    const detail::TileContent& theirs = other.impl_->content(key);
    for (const auto& [id, cells] : theirs.surveys) contentFor(key).surveys[id] = cells;
    const auto& their_descriptors = other.impl_->descriptors(key);
    if (!their_descriptors.empty()) {
      auto& mine = descriptorsFor(key);
      mine.insert(mine.end(), their_descriptors.begin(), their_descriptors.end());
    }
  }
  IngestReport report = impl_->commit(change, progress);
  report.observations = counts.observations;
  report.replaced = counts.replaced;
  return report;
}

void TileStore::putDescriptors(const std::string& survey_id,
                               const std::vector<DescriptorRecord>& records,
                               const std::string& kind) {
  if (survey_id.empty()) throw ConfigError("a survey needs a non-empty id");
  const auto lock = impl_->beginWrite();
  if (!impl_->surveys.count(survey_id)) {
    throw ConfigError(fmt::format("{}: survey '{}' is not in the store; ingest it first",
                                  impl_->folder.string(), survey_id));
  }
  Impl::Change change;
  for (const TileKey& key : impl_->tilesOfSurvey(survey_id)) {
    std::vector<DescriptorRecord> d = impl_->descriptors(key);
    eraseSurveyRecords(d, survey_id);
    change.descriptors[key] = std::move(d);
  }
  impl_->addDescriptors(change, survey_id, {records, kind});
  SurveyInfo info = impl_->surveys.at(survey_id);
  info.descriptor_kind = records.empty() ? std::string() : kind;
  change.surveys[survey_id] = info;
  impl_->commit(change, nullptr);
}

std::vector<Cell> TileStore::cellsOfTile(const TileKey& key) const { return impl_->fused(key); }

std::vector<TileKey> TileStore::tilesInBox(const Eigen::Vector2d& min_P,
                                           const Eigen::Vector2d& max_P) const {
  std::vector<TileKey> out;
  const double size = impl_->options.tiling.tile_size_m;
  for (const auto& [key, t] : impl_->tiles) {
    const double x0 = key.x * size, y0 = key.y * size;
    if (x0 <= max_P.x() && x0 + size >= min_P.x() && y0 <= max_P.y() && y0 + size >= min_P.y()) {
      out.push_back(key);
    }
  }
  return out;
}

std::vector<TileKey> TileStore::tilesNear(const Eigen::Vector3d& centre_P, double radius_m) const {
  std::vector<TileKey> out;
  const double size = impl_->options.tiling.tile_size_m;
  for (const TileKey& key :
       tilesInBox(centre_P.head<2>().array() - radius_m, centre_P.head<2>().array() + radius_m)) {
    // Distance from the centre to the tile's square.
    const double dx =
        std::max({key.x * size - centre_P.x(), 0.0, centre_P.x() - (key.x + 1) * size});
    const double dy =
        std::max({key.y * size - centre_P.y(), 0.0, centre_P.y() - (key.y + 1) * size});
    if (std::hypot(dx, dy) <= radius_m) out.push_back(key);
  }
  return out;
}

std::vector<Cell> TileStore::cellsInBox(const Eigen::Vector3d& corner_a_P,
                                        const Eigen::Vector3d& corner_b_P) const {
  std::vector<Cell> out;
  const TilingScheme& tiling = impl_->options.tiling;
  const Eigen::Vector3d min_P = corner_a_P.cwiseMin(corner_b_P);
  const Eigen::Vector3d max_P = corner_a_P.cwiseMax(corner_b_P);
  for (const TileKey& key : tilesInBox(min_P.head<2>(), max_P.head<2>())) {
    const std::int32_t i0 = tiling.cellOf(key, withinTileX(tiling, key, min_P)).i;
    const std::int32_t i1 = tiling.cellOf(key, withinTileX(tiling, key, max_P)).i;
    impl_->forCellsInSlab(key, i0, i1, [&](const Cell& c) {
      if ((c.centre_P.array() >= min_P.array()).all() &&
          (c.centre_P.array() <= max_P.array()).all()) {
        out.push_back(c);
      }
    });
  }
  return out;
}

std::vector<Cell> TileStore::cellsInBox(const Geodetic& a, const Geodetic& b) const {
  const ProjectedCrs& crs = impl_->options.crs;
  const double lat0 = std::min(a.latitude_deg, b.latitude_deg),
               lat1 = std::max(a.latitude_deg, b.latitude_deg);
  // Longitudes as seen from the projection's central meridian (within 180 degrees of it), so that
  // a box across the antimeridian (179.999 to -179.999, or to 180.001) is the narrow box it means
  // in a zone there, not the band round the globe its sorted corners would be.
  const double central_lon = crs.centralMeridian_deg();
  const auto nearCentral = [&](double lon) {
    return central_lon + std::remainder(lon - central_lon, 360.0);
  };
  const double lon0 = std::min(nearCentral(a.longitude_deg), nearCentral(b.longitude_deg)),
               lon1 = std::max(nearCentral(a.longitude_deg), nearCentral(b.longitude_deg));
  const double h0 = std::min(a.height_m, b.height_m), h1 = std::max(a.height_m, b.height_m);
  // The projected box around the geodetic box's edges, then the exact test. The edges are curves
  // in the projection (a parallel bulges toward the equator at the central meridian, by about
  // 470 m over two degrees at 52 N, so the corners alone do not bound it): each edge is sampled,
  // the central meridian's crossing included, and the samples' box widened by a metre (the
  // sagitta between samples is below a millimetre for boxes of a few degrees).
  constexpr int kSamplesPerEdge = 64;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  const auto include = [&](double lat, double lon) {
    const Eigen::Vector3d p = crs.toProjected({lat, lon, 0.0});
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (int k = 0; k <= kSamplesPerEdge; ++k) {
    const double f = double(k) / kSamplesPerEdge;
    for (double lat : {lat0, lat1}) include(lat, lon0 + f * (lon1 - lon0));
    for (double lon : {lon0, lon1}) include(lat0 + f * (lat1 - lat0), lon);
  }
  if (central_lon > lon0 && central_lon < lon1)
    for (double lat : {lat0, lat1}) include(lat, central_lon);
  lo -= Eigen::Vector3d(1.0, 1.0, 0.0);
  hi += Eigen::Vector3d(1.0, 1.0, 0.0);
  lo.z() = h0;
  hi.z() = h1;
  std::vector<Cell> out;
  for (const Cell& c : cellsInBox(lo, hi)) {
    const Geodetic g = crs.toGeodetic(c.centre_P);
    const double lon = nearCentral(g.longitude_deg);
    if (g.latitude_deg >= lat0 && g.latitude_deg <= lat1 && lon >= lon0 && lon <= lon1) {
      out.push_back(c);
    }
  }
  return out;
}

std::vector<Cell> TileStore::cellsInRadius(const Eigen::Vector3d& centre_P, double radius_m) const {
  std::vector<Cell> out;
  const TilingScheme& tiling = impl_->options.tiling;
  const Eigen::Vector3d reach = Eigen::Vector3d::Constant(radius_m);
  for (const TileKey& key : tilesNear(centre_P, radius_m)) {
    const std::int32_t i0 = tiling.cellOf(key, withinTileX(tiling, key, centre_P - reach)).i;
    const std::int32_t i1 = tiling.cellOf(key, withinTileX(tiling, key, centre_P + reach)).i;
    impl_->forCellsInSlab(key, i0, i1, [&](const Cell& c) {
      if ((c.centre_P - centre_P).norm() <= radius_m) out.push_back(c);
    });
  }
  return out;
}

std::vector<Cell> TileStore::cellsInRadius(const Geodetic& centre, double radius_m) const {
  return cellsInRadius(impl_->options.crs.toProjected(centre), radius_m);
}

std::vector<Cell> TileStore::cellsOfClass(int class_id) const {
  std::vector<Cell> out;
  for (const auto& [key, t] : impl_->tiles) {
    for (const Cell& c : impl_->fused(key))
      if (c.class_id == class_id) out.push_back(c);
  }
  return out;
}

std::vector<DescriptorRecord> TileStore::descriptorsNear(const Eigen::Vector3d& centre_P,
                                                         double radius_m) const {
  std::vector<DescriptorRecord> out;
  for (const TileKey& key : tilesNear(centre_P, radius_m)) {
    for (const DescriptorRecord& r : impl_->descriptors(key))
      if ((r.position_P - centre_P).head<2>().norm() <= radius_m) out.push_back(r);
  }
  return out;
}

const std::vector<DescriptorRecord>& TileStore::descriptorsOfTile(const TileKey& key) const {
  return impl_->descriptors(key);
}

std::vector<std::string> TileStore::surveysOfTile(const TileKey& key) const {
  if (!impl_->tiles.count(key)) return {};
  return impl_->content(key).surveysWithCells();
}

std::vector<fs::path> TileStore::unnamedFiles() const { return impl_->unnamedFiles(); }

void TileStore::dropCaches() const { impl_->clearCaches(); }

fs::path TileStore::tilePath(const TileKey& key) const {
  const auto it = impl_->tiles.find(key);
  if (it == impl_->tiles.end()) {
    throw ConfigError(fmt::format("{}: no tile {}", impl_->folder.string(), key.name()));
  }
  return impl_->folder / it->second.file;
}

}  // namespace gprmap::tiles
