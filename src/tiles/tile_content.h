#pragma once
// What a tile holds in memory: every survey's contribution per cell, kept apart (fusion.h), and the
// fused cells derived from them. Private to tiles.

#include <map>
#include <string>
#include <vector>

#include "gprmap/tiles/fusion.h"
#include "gprmap/tiles/tile_store.h"
#include "gprmap/tiles/tiling.h"

namespace gprmap::tiles::detail {

struct CellEvidence {
  float log_odds = 0.0f;
  std::vector<float> class_evidence;  ///< per class id (classList().size())
  float depth_sum_m = 0.0f;           ///< sum of confidence * depth
  float totalEvidence() const;
};

using SurveyCells = std::map<CellIndex, CellEvidence>;

struct TileContent {
  TileKey key;
  std::map<std::string, SurveyCells> surveys;  ///< by survey id (sorted: fusion order is fixed)
  bool empty() const;
  /// The ids of the surveys with cells here (sorted), as the manifest lists them.
  std::vector<std::string> surveysWithCells() const;
};

/// Adds one observation of a survey to its cell (log-odds clamped per survey).
void addObservation(SurveyCells& cells, const CellIndex& cell, const Observation& observation,
                    const FusionOptions& fusion);

/// The fused, occupied cells of a tile, by cell index.
std::vector<Cell> fusedCells(const TileContent& tile, const TilingScheme& tiling,
                             const FusionOptions& fusion);

}  // namespace gprmap::tiles::detail
