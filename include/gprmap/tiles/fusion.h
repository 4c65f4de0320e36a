#pragma once
/// \file
/// How observations become cell evidence. Each survey's contribution to a cell is kept apart:
/// its log-odds (every observation adds `hit_log_odds` times its confidence, clamped to
/// [min_log_odds, max_log_odds]), per-class evidence (the sum of confidences per class) and the
/// evidence-weighted depth. The fused cell sums the surveys' log-odds (clamped again), and its
/// class is the one with the most evidence over all surveys. Keeping contributions apart is what
/// lets a survey be re-ingested (replaced) and two stores be merged exactly.

#include <Eigen/Core>

namespace gprmap::tiles {

struct FusionOptions {
  double hit_log_odds = 0.85;      ///< log(0.7 / 0.3): OctoMap's default hit probability 0.7
  double min_log_odds = -2.0;      ///< clamping (about p = 0.12), as OctoMap's defaults
  double max_log_odds = 3.5;       ///< (about p = 0.97)
  double occupied_log_odds = 0.0;  ///< cells above this are occupied (p > 0.5)
  void validate() const;           ///< throws ConfigError
  bool operator==(const FusionOptions& o) const {
    return hit_log_odds == o.hit_log_odds && min_log_odds == o.min_log_odds &&
           max_log_odds == o.max_log_odds && occupied_log_odds == o.occupied_log_odds;
  }
};

/// One observation of something at a position of the project CRS.
struct Observation {
  Eigen::Vector3d position_P = Eigen::Vector3d::Zero();
  int class_id = 0;
  float confidence = 1.0f;  ///< 0..1
  float depth_m = 0.0f;     ///< below the ground surface
  int line = 0;             ///< survey line, for provenance
};

}  // namespace gprmap::tiles
