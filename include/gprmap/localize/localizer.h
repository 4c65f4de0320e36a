#pragma once
/// \file
/// Localization against the map's descriptor records: a query (one A-scan, or a short sequence of
/// traces with the odometry between them) and a prior position with an uncertainty radius; the
/// records of the tiles within that radius are searched and the best position returned.
///
/// - kCorrelation: the single A-scan's best normalized cross-correlation with any record (the
///   non-learned baseline); the position is the record's.
/// - kSequence: the sequence matched jointly along the database's lines, as a histogram filter
///   over positions along each line: every hypothesis (line, start position in steps of a tenth of
///   the database's trace spacing, direction) is scored by the mean correlation of each query trace
///   with the database descriptor interpolated at its odometry position; the best hypothesis gives
///   a position between database traces.
/// The position returned is that of the query's first trace.
///
/// How the records within the prior are searched (`LocalizeOptions::search`):
/// - kExact: every record within the prior is scored (the baseline; what a prior of a few metres
///   needs anyway).
/// - kIndex: each tile's records are indexed once (FAISS IVF, descriptor_index.h); per query trace
///   only the `candidates` records of largest zero-lag correlation within the prior are taken
///   from each tile's index, then scored exactly (lags; for sequences the hypotheses that put a
///   query trace on a candidate).
/// - kAuto: kIndex when the prior holds more than `index_above` records, kExact otherwise.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/localize/descriptor_index.h"
#include "gprmap/tiles/tile_store.h"

namespace gprmap::localize {

enum class LocalizeMethod { kCorrelation, kSequence };

enum class DescriptorSearch { kAuto, kIndex, kExact };
DescriptorSearch descriptorSearchFromName(const std::string& name);  ///< "auto" | "index" | "exact"
const char* descriptorSearchName(DescriptorSearch search);

struct LocalizeOptions {
  LocalizeMethod method = LocalizeMethod::kSequence;
  /// Samples of time shift allowed (antenna height changes); learned descriptors ("netvlad/...")
  /// are matched at lag 0 whatever this says.
  int max_lag = 2;
  double sub_trace_step = 0.1;  ///< sequence: hypothesis step, in database trace spacings
  int refine_best = 16;         ///< sequence: coarse hypotheses refined at the fine step
  DescriptorSearch search = DescriptorSearch::kAuto;
  std::size_t index_above = 20000;  ///< kAuto: records within the prior above which to index
  std::size_t candidates = 32;      ///< kIndex: per query trace and tile
  DescriptorIndexOptions index;     ///< kIndex: how each tile's records are indexed
  /// Learned descriptors (NetVLAD) are PCA-whitened with the statistics of the map's records of
  /// their kind before matching (descriptor_whitening.h): those in the tiles near the prior
  /// (StoreLocalizer, cached per set of tiles) or those given (localize()). kIndex takes its
  /// candidates from the raw descriptors and scores them whitened. A prior holding a single record
  /// is matched unwhitened.
  bool whiten = true;
  /// A match at least this far (horizontally) from the answer is another place: the best of those
  /// is the result's runner-up, and the answer's margin over it says how distinct the answer is.
  double distinct_m = 0.25;
  void validate() const;  ///< throws ConfigError
};

struct LocalizeQuery {
  std::vector<std::vector<float>> descriptors;  ///< one per trace, in order of travel
  std::string
      kind;  ///< what they are (ascan_descriptor.h); must match the records' when both are set
  double spacing_m = 0.0;  ///< distance travelled between consecutive traces (sequences)
  Eigen::Vector3d prior_P = Eigen::Vector3d::Zero();
  /// Bounds the first trace's position (the one returned); a sequence's later traces may lie up
  /// to (traces - 1) x spacing_m beyond it.
  double radius_m = 1.0;
  /// Other descriptions of the same traces, each like `descriptors` (NetVLAD's with the time zero
  /// moved a little, since that descriptor has no lags to absorb a shift): the result is the
  /// best-scoring match of any of them. With kIndex their candidates are those of `descriptors`.
  std::vector<std::vector<std::vector<float>>> alternatives;
};

/// When an answer is doubtful, for descriptors of `kind` matched as one A-scan or as a sequence: a
/// score below `score` (the scan matches nothing well: not the map's ground, or changed ground)
/// or a margin over the runner-up below `margin` (another place fits nearly as well). Chosen on
/// the localization protocol (models/netvlad.md, "Doubtful answers").
struct DoubtThresholds {
  double score = 0.0, margin = 0.0;
};
DoubtThresholds doubtThresholds(const std::string& kind, bool one_scan);

struct LocalizeResult {
  Eigen::Vector3d position_P = Eigen::Vector3d::Zero();
  double score = 0.0;              ///< mean normalized cross-correlation, -1..1
  tiles::DescriptorRecord record;  ///< the database record nearest the position
  /// The records of the best distinct matches, best first (at most 5; the first is `record`),
  /// and their scores: a second match far away scoring near the first is an ambiguous answer.
  std::vector<tiles::DescriptorRecord> top;
  std::vector<double> top_scores;
  /// The best match at least `LocalizeOptions::distinct_m` from the answer over every description
  /// of the query, if any was scored: a small margin (score - runner_up_score) means another
  /// place fits about as well. (A sequence's places are its hypotheses' first traces; those not
  /// refined score a little lower than they would.)
  std::optional<double> runner_up_score;
  Eigen::Vector3d runner_up_P = Eigen::Vector3d::Zero();
  /// The thresholds applied (doubtThresholds of the records' kind and the method), and which
  /// fired: the score below its floor, the margin below its threshold (never without a runner-up).
  DoubtThresholds doubt_thresholds;
  bool low_score = false, small_margin = false;
  bool doubtful() const { return low_score || small_margin; }
  std::size_t searched = 0;  ///< records within the prior radius
  std::size_t scored = 0;    ///< records (or hypotheses' first records) scored exactly
  bool indexed = false;      ///< found through the tiles' indexes (kIndex)
};

/// Searches `records` exactly (those within the prior radius are used; `options.search` is not
/// looked at). Throws ConfigError for an empty query, descriptors of another kind or length than
/// the records', a sequence without spacing, and FormatError when no record lies within the prior
/// radius.
LocalizeResult localize(const std::vector<tiles::DescriptorRecord>& records,
                        const LocalizeQuery& query, const LocalizeOptions& options);

/// Localization against a store, for many queries: only the tiles within a prior are read, and
/// each tile's index (kIndex) is built the first time a query needs it and kept until the store
/// is written or a query asks for other index options. Errors as localize(), and FormatError naming
/// the store when no record lies within the prior (tiles without descriptors, or a prior outside
/// the map).
class StoreLocalizer {
 public:
  explicit StoreLocalizer(const tiles::TileStore& store);
  ~StoreLocalizer();
  StoreLocalizer(StoreLocalizer&&) noexcept;
  LocalizeResult locate(const LocalizeQuery& query, const LocalizeOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One query against a store (a StoreLocalizer used once).
LocalizeResult localizeInStore(const tiles::TileStore& store, const LocalizeQuery& query,
                               const LocalizeOptions& options);

}  // namespace gprmap::localize
