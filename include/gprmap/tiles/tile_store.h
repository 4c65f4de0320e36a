#pragma once
/// \file
/// The tile store: a folder with `tileset.json` (schemas/tileset.schema.json) and one OpenVDB
/// file per tile (tiles/README.md specifies the format). A store has one projected CRS and one
/// tiling scheme, fixed when it is created.
///
/// Writes (ingest, removeSurvey, merge, putDescriptors) take an exclusive lock on STORE/.lock,
/// write every changed tile as a new versioned file (atomically), then the manifest (atomically),
/// and only then marks the superseded files: a writer killed at any point leaves the store as it
/// was before, readable. A reader sees either the old or the new manifest, and the files it names
/// are never modified in place; superseded ones stay for 10 minutes (a later writer removes them
/// and any leftovers), so a reader that opened the store before a commit reads on meanwhile.
///
/// Thread safety: one TileStore object per thread; several processes may read while one writes.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gprmap/core/crs.h"
#include "gprmap/core/error.h"
#include "gprmap/core/progress.h"
#include "gprmap/tiles/fusion.h"
#include "gprmap/tiles/tiling.h"

namespace gprmap::tiles {

struct StoreOptions {
  ProjectedCrs crs{31, true};
  TilingScheme tiling;
  FusionOptions fusion;
  void validate() const;  ///< throws ConfigError
};

/// A fused cell as queries return it.
struct Cell {
  TileKey tile;
  CellIndex index;
  Eigen::Vector3d centre_P = Eigen::Vector3d::Zero();  ///< in the store's CRS
  float log_odds = 0.0f;
  int class_id = 0;
  float confidence = 0.0f;  ///< share of the cell's class evidence that names its class, 0..1
  float depth_m = 0.0f;     ///< evidence-weighted depth below the ground surface
};

/// An A-scan descriptor record kept with the tile holding its position (localize fills them).
struct DescriptorRecord {
  Eigen::Vector3d position_P = Eigen::Vector3d::Zero();
  std::string survey;
  std::int32_t line = 0;
  std::int32_t trace = 0;
  std::vector<float> vector;
  std::string kind;  ///< what the vector is (the survey's descriptor kind, see putDescriptors)
};

/// A survey's descriptor records and what they are (see TileStore::putDescriptors).
struct SurveyDescriptors {
  std::vector<DescriptorRecord> records;
  std::string kind;
};

struct TileInfo {
  TileKey key;
  std::string file;  ///< relative to the store
  std::int64_t version = 0;
  std::size_t cells = 0;  ///< occupied cells
  std::string checksum;   ///< "crc32:xxxxxxxx" of the file
  std::vector<std::string> surveys;
  std::string descriptor_file;  ///< empty: none
  std::size_t descriptors = 0;
  std::string descriptor_checksum;
};

struct SurveyInfo {
  std::string id;
  std::string source;  ///< where it came from (a survey folder, another store)
  /// Of its data (`gprmap run`: the lines' files, surveyFingerprint in survey_folder.h); empty:
  /// not known (older stores, or a caller that does not say).
  std::string fingerprint;
  std::size_t observations = 0;
  std::string ingested_utc;     ///< ISO 8601
  std::string descriptor_kind;  ///< of its descriptor records; empty when it has none
};

/// Where a survey's data came from: its path (as SurveyInfo::source) and, if known, a fingerprint
/// of the data, which tells one data set at two paths, or two at one path, apart.
struct SurveySource {
  std::string path;
  std::string fingerprint;
  SurveySource(std::string p = {}, std::string f = {})
      : path(std::move(p)), fingerprint(std::move(f)) {}
  SurveySource(const char* p) : path(p) {}
};

struct IngestReport {
  std::size_t observations = 0;
  std::size_t outside_vertical_range = 0;  ///< dropped
  std::size_t tiles_written = 0;
  std::size_t tiles_removed = 0;
  bool replaced = false;  ///< the survey was in the store already
};

class TileStore {
 public:
  /// Creates a store in `folder` (created if missing; must not hold a store already). Throws
  /// ConfigError for invalid options or an existing store, IoError when it cannot write.
  static TileStore create(const std::filesystem::path& folder, const StoreOptions& options);
  /// Opens a store; throws IoError (no store there) or FormatError (manifest malformed or
  /// invalid, naming the file).
  static TileStore open(const std::filesystem::path& folder);
  /// Opens the store in `folder`, or creates it with `options` when there is none. An existing
  /// store whose CRS or tiling differs from `options` is a ConfigError.
  static TileStore openOrCreate(const std::filesystem::path& folder, const StoreOptions& options);

  ~TileStore();
  TileStore(TileStore&&) noexcept;
  TileStore& operator=(TileStore&&) noexcept;

  const std::filesystem::path& folder() const;
  const StoreOptions& options() const;
  std::vector<TileInfo> tiles() const;
  std::vector<SurveyInfo> surveys() const;
  std::int64_t revision() const;  ///< +1 per committed write

  /// Fuses the observations of survey `survey_id` (positions in the store's CRS) into the tiles,
  /// replacing what that survey contributed before. `progress` (if given) counts tiles written
  /// and may cancel (nothing is committed then). Throws ConfigError (empty id), IoError, and
  /// StoreLockedError when another writer holds the lock.
  /// With `descriptors`, the survey's descriptor records are replaced in the same commit (see
  /// putDescriptors), so that a killed writer never leaves cells without their descriptors.
  /// A survey is known by its id and its source: the same id from another (non-empty) source is
  /// another survey that would take the first one's place, a ConfigError unless
  /// `replace_other_source` (requireSameSource). Data already in the store under another id (the
  /// same fingerprint, or the same path where a fingerprint is not known) is fused with a warning:
  /// its evidence counts twice.
  IngestReport ingest(const std::string& survey_id, const SurveySource& source,
                      const std::vector<Observation>& observations, Progress* progress = nullptr,
                      const SurveyDescriptors* descriptors = nullptr,
                      bool replace_other_source = false);
  /// ConfigError naming both sources when the store holds `survey_id` from a source other than
  /// `source` (either path empty counts as the same: a source not recorded), unless
  /// `replace_other_source`. Where both fingerprints are known they decide: the same data at
  /// another path is the survey moved (accepted), other data at the same path (a folder refilled,
  /// files changed) another survey (refused).
  void requireSameSource(const std::string& survey_id, const SurveySource& source,
                         bool replace_other_source = false) const;
  /// Removes a survey's contribution (cells, descriptors, record); false if it was not there.
  bool removeSurvey(const std::string& survey_id);
  /// Brings every survey of `other` into this store (a survey present in both, from the same
  /// source, takes `other`'s contribution, as a re-ingest would; the same id from another source
  /// is a ConfigError before anything is written, unless `replace_other_source`: then `other`'s
  /// takes its place). Same CRS, tiling and fusion settings required (ConfigError).
  IngestReport merge(const TileStore& other, Progress* progress = nullptr,
                     bool replace_other_source = false);
  /// ConfigError naming both stores unless `other` has this store's CRS, tiling and fusion
  /// settings (what merge requires).
  void requireMergeable(const TileStore& other) const;
  /// Replaces the descriptor records of `survey_id` with `records` (each kept in the tile that
  /// holds its position); `kind` says what the vectors are (kept in the manifest's survey entry and
  /// handed back with every record). All vectors must have the same length.
  void putDescriptors(const std::string& survey_id, const std::vector<DescriptorRecord>& records,
                      const std::string& kind);

  /// Occupied cells inside the box between two corners, in any order (store CRS).
  std::vector<Cell> cellsInBox(const Eigen::Vector3d& corner_a_P,
                               const Eigen::Vector3d& corner_b_P) const;
  /// Occupied cells inside a WGS84 box: latitudes and longitudes between the corners' (degrees),
  /// ellipsoidal heights between theirs.
  std::vector<Cell> cellsInBox(const Geodetic& corner_a, const Geodetic& corner_b) const;
  /// Occupied cells within `radius_m` (3D) of a position.
  std::vector<Cell> cellsInRadius(const Eigen::Vector3d& centre_P, double radius_m) const;
  std::vector<Cell> cellsInRadius(const Geodetic& centre, double radius_m) const;
  /// Occupied cells of a class, over the whole store.
  std::vector<Cell> cellsOfClass(int class_id) const;
  /// Every occupied cell of one tile (empty for a tile the store does not have).
  std::vector<Cell> cellsOfTile(const TileKey& key) const;
  /// Tiles whose square meets the horizontal box [min_P, max_P] (store CRS; heights ignored).
  std::vector<TileKey> tilesInBox(const Eigen::Vector2d& min_P, const Eigen::Vector2d& max_P) const;
  /// Tiles within `radius_m` (horizontally) of a position.
  std::vector<TileKey> tilesNear(const Eigen::Vector3d& centre_P, double radius_m) const;
  /// Descriptor records within `radius_m` (horizontally) of a position; only the tiles that
  /// reach that far are read.
  std::vector<DescriptorRecord> descriptorsNear(const Eigen::Vector3d& centre_P,
                                                double radius_m) const;
  /// The descriptor records of one tile (empty for a tile without any), read once and kept: the
  /// reference stays valid until this store object is next written (revision() changes).
  const std::vector<DescriptorRecord>& descriptorsOfTile(const TileKey& key) const;

  /// Path of a tile's current OpenVDB file (for exporters and validators).
  std::filesystem::path tilePath(const TileKey& key) const;
  /// The surveys whose cells a tile's file holds, by id (read from the file; the manifest's
  /// TileInfo::surveys is what writes go by). Empty for a tile the store does not have.
  std::vector<std::string> surveysOfTile(const TileKey& key) const;
  /// Files under tiles/ that the manifest does not name: superseded versions within their grace
  /// period and a dead writer's leftovers (a write removes those past the grace period).
  std::vector<std::filesystem::path> unnamedFiles() const;
  /// Forgets the tiles and descriptor records read so far (a pass over every tile need not hold
  /// them all); later queries read them again. References from descriptorsOfTile become invalid.
  void dropCaches() const;

  struct Impl;

 private:
  explicit TileStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Thrown when another process holds the store's write lock.
class StoreLockedError : public IoError {
 public:
  using IoError::IoError;
};

}  // namespace gprmap::tiles
