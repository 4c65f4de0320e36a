#include "tile_content.h"

#include <algorithm>

#include "gprmap/core/classes.h"

namespace gprmap::tiles::detail {

float CellEvidence::totalEvidence() const {
  float sum = 0.0f;
  for (float e : class_evidence) sum += e;
  return sum;
}

bool TileContent::empty() const {
  for (const auto& [id, cells] : surveys)
    if (!cells.empty()) return false;
  return true;
}

std::vector<std::string> TileContent::surveysWithCells() const {
  std::vector<std::string> out;
  for (const auto& [id, cells] : surveys)
    if (!cells.empty()) out.push_back(id);
  return out;
}

void addObservation(SurveyCells& cells, const CellIndex& cell, const Observation& o,
                    const FusionOptions& fusion) {
  CellEvidence& e = cells[cell];
  if (e.class_evidence.empty()) e.class_evidence.assign(classList().size(), 0.0f);
  const float confidence = std::clamp(o.confidence, 0.0f, 1.0f);
  e.log_odds = static_cast<float>(std::clamp(e.log_odds + fusion.hit_log_odds * confidence,
                                             fusion.min_log_odds, fusion.max_log_odds));
  e.class_evidence.at(static_cast<std::size_t>(o.class_id)) += confidence;
  e.depth_sum_m += confidence * o.depth_m;
}

std::vector<Cell> fusedCells(const TileContent& tile, const TilingScheme& tiling,
                             const FusionOptions& fusion) {
  std::map<CellIndex, CellEvidence> sum;
  for (const auto& [id, cells] : tile.surveys) {
    for (const auto& [index, e] : cells) {
      CellEvidence& s = sum[index];
      if (s.class_evidence.empty()) s.class_evidence.assign(e.class_evidence.size(), 0.0f);
      s.log_odds += e.log_odds;
      for (std::size_t c = 0; c < e.class_evidence.size(); ++c)
        s.class_evidence[c] += e.class_evidence[c];
      s.depth_sum_m += e.depth_sum_m;
    }
  }
  std::vector<Cell> out;
  for (const auto& [index, s] : sum) {
    const float log_odds = static_cast<float>(
        std::clamp(static_cast<double>(s.log_odds), fusion.min_log_odds, fusion.max_log_odds));
    if (!(log_odds > fusion.occupied_log_odds)) continue;
    const auto best = std::max_element(s.class_evidence.begin(), s.class_evidence.end());
    const float total = s.totalEvidence();
    Cell c;
    c.tile = tile.key;
    c.index = index;
    c.centre_P = tiling.cellCentre(tile.key, index);
    c.log_odds = log_odds;
    c.class_id = static_cast<int>(best - s.class_evidence.begin());
    c.confidence = total > 0.0f ? *best / total : 0.0f;
    c.depth_m = total > 0.0f ? s.depth_sum_m / total : 0.0f;
    out.push_back(c);
  }
  return out;
}

}  // namespace gprmap::tiles::detail
