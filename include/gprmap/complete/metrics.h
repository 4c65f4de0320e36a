#pragma once
/// \file
/// Completion metrics, in metres of the scene frame (no normalization):
///  - pred_gt: mean over predicted points of the squared distance to the nearest truth point,
///    gt_pred the same from truth to prediction, cd_l2 = pred_gt + gt_pred (Chamfer distance with
///    squared L2); all three reported in cm^2 (1 cm^2 = 1e-4 m^2);
///  - F-score at a threshold t: precision (predicted points within t of the truth), recall (truth
///    points within t of the prediction), their harmonic mean;
///  - mIoU of the completed cloud's classes: a predicted point's true class is that of its nearest
///    truth point (how far it lies is the distances' business); the IoU of each object class
///    present in the prediction or the truth, averaged;
///  - the same restricted to the missing region: truth points farther than `missing_radius_m` from
///    every input point, and the predicted points whose nearest truth point is one of them.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <vector>

#include "gprmap/complete/dense_cloud.h"
#include "gprmap/io/point_cloud.h"

namespace gprmap::complete {

struct CloudMetrics {
  double cd_l2_cm2 = 0.0, pred_gt_cm2 = 0.0, gt_pred_cm2 = 0.0;  ///< NaN when a side is empty
  double precision = 0.0, recall = 0.0, f_score = 0.0;
  std::optional<double> miou;  ///< when the method gives classes
  std::size_t predicted = 0, truth = 0;
};

struct CompletionMetrics {
  CloudMetrics all, missing;
};

inline constexpr double kMissingRadius_m = 0.1;

/// The mean of each metric over `metrics` (of several examples), over the finite values only;
/// miou where `with_classes` (NaN where no example has one). predicted and truth are summed.
CloudMetrics meanMetrics(const std::vector<CloudMetrics>& metrics, bool with_classes);

/// `{"cd_l2", "pred_gt", "gt_pred", "f_score", "precision", "recall", "miou"}`, null for what is
/// not finite (or no miou).
nlohmann::json toJson(const CloudMetrics& metrics);

CompletionMetrics completionMetrics(const DenseCloud& prediction,
                                    const std::vector<io::LabelledPoint>& truth,
                                    const std::vector<Eigen::Vector3d>& input, double threshold_m,
                                    bool with_classes, double missing_radius_m = kMissingRadius_m);

/// Objects in a cloud: connected components of points closer than `tolerance_m` (PCL's Euclidean
/// clustering), ignoring components of fewer than `min_points`.
int countObjects(const std::vector<Eigen::Vector3d>& points, double tolerance_m,
                 int min_points = 1);

}  // namespace gprmap::complete
