#include "gprmap/complete/metrics.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "pcl_points.h"

namespace gprmap::complete {
namespace {

double harmonic(double a, double b) { return a + b > 0.0 ? 2.0 * a * b / (a + b) : 0.0; }

/// Mean of the finite values.
struct Mean {
  double sum = 0.0;
  int n = 0;
  void add(double v) {
    if (std::isfinite(v)) sum += v, ++n;
  }
  double value() const { return n ? sum / n : std::numeric_limits<double>::quiet_NaN(); }
};

}  // namespace

CompletionMetrics completionMetrics(const DenseCloud& prediction,
                                    const std::vector<io::LabelledPoint>& truth_points,
                                    const std::vector<Eigen::Vector3d>& input, double threshold_m,
                                    bool with_classes, double missing_radius_m) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double t2 = threshold_m * threshold_m;
  std::vector<Eigen::Vector3d> truth;
  for (const io::LabelledPoint& p : truth_points) truth.push_back(p.position_m.cast<double>());
  const NearestIndex truth_index(truth), pred_index(prediction.positions), input_index(input);

  std::vector<bool> missing(truth.size(), input.empty());
  if (!input_index.empty())
    for (std::size_t i = 0; i < truth.size(); ++i)
      missing[i] = input_index.nearest(truth[i]).second > missing_radius_m * missing_radius_m;

  CompletionMetrics m;
  struct Sums {
    double d2 = 0.0;
    std::size_t n = 0, hits = 0;
  };
  Sums pred_all, pred_missing, gt_all, gt_missing;
  // Class confusion counts over predicted points: [predicted][true].
  std::vector<std::vector<std::size_t>> confusion(256, std::vector<std::size_t>(256, 0));
  std::vector<std::vector<std::size_t>> confusion_missing = confusion;
  for (std::size_t i = 0; i < prediction.size(); ++i) {
    if (truth_index.empty()) break;
    const auto [j, d2] = truth_index.nearest(prediction.positions[i]);
    const bool hit = d2 <= t2;
    pred_all.d2 += d2, ++pred_all.n, pred_all.hits += hit;
    const int true_class = truth_points[static_cast<std::size_t>(j)].class_id;
    ++confusion[prediction.class_id[i]][static_cast<std::size_t>(true_class)];
    if (missing[static_cast<std::size_t>(j)]) {
      pred_missing.d2 += d2, ++pred_missing.n, pred_missing.hits += hit;
      ++confusion_missing[prediction.class_id[i]][static_cast<std::size_t>(true_class)];
    }
  }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double d2 = pred_index.empty() ? nan : pred_index.nearest(truth[i]).second;
    const bool hit = !pred_index.empty() && d2 <= t2;
    gt_all.d2 += d2, ++gt_all.n, gt_all.hits += hit;
    if (missing[i]) gt_missing.d2 += d2, ++gt_missing.n, gt_missing.hits += hit;
  }
  auto miou = [&](const std::vector<std::vector<std::size_t>>& c) {
    std::set<std::size_t> classes;
    for (std::size_t p = 1; p < 256; ++p)
      for (std::size_t t = 0; t < 256; ++t)
        if (c[p][t] > 0) classes.insert(p), classes.insert(t);
    for (const io::LabelledPoint& p : truth_points) classes.insert(p.class_id);
    classes.erase(0);
    if (classes.empty()) return nan;
    double sum = 0.0;
    for (std::size_t k : classes) {
      std::size_t inter = c[k][k], uni = 0;
      for (std::size_t o = 0; o < 256; ++o) uni += c[k][o] + c[o][k];
      uni -= c[k][k];
      sum += uni > 0 ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
    }
    return sum / static_cast<double>(classes.size());
  };
  auto fill = [&](CloudMetrics& out, const Sums& pred, const Sums& gt,
                  const std::vector<std::vector<std::size_t>>& c) {
    constexpr double kCm2 = 1e4;
    out.predicted = pred.n;
    out.truth = gt.n;
    out.pred_gt_cm2 = pred.n ? kCm2 * pred.d2 / static_cast<double>(pred.n) : nan;
    out.gt_pred_cm2 = gt.n && !pred_index.empty() ? kCm2 * gt.d2 / static_cast<double>(gt.n) : nan;
    out.cd_l2_cm2 = out.pred_gt_cm2 + out.gt_pred_cm2;
    out.precision = pred.n ? static_cast<double>(pred.hits) / static_cast<double>(pred.n) : 0.0;
    out.recall = gt.n ? static_cast<double>(gt.hits) / static_cast<double>(gt.n) : 0.0;
    out.f_score = harmonic(out.precision, out.recall);
    if (with_classes) out.miou = miou(c);
  };
  fill(m.all, pred_all, gt_all, confusion);
  fill(m.missing, pred_missing, gt_missing, confusion_missing);
  return m;
}

CloudMetrics meanMetrics(const std::vector<CloudMetrics>& metrics, bool with_classes) {
  Mean cd, pred_gt, gt_pred, precision, recall, f_score, miou;
  CloudMetrics out;
  for (const CloudMetrics& m : metrics) {
    cd.add(m.cd_l2_cm2), pred_gt.add(m.pred_gt_cm2), gt_pred.add(m.gt_pred_cm2);
    precision.add(m.precision), recall.add(m.recall), f_score.add(m.f_score);
    if (m.miou) miou.add(*m.miou);
    out.predicted += m.predicted, out.truth += m.truth;
  }
  out.cd_l2_cm2 = cd.value(), out.pred_gt_cm2 = pred_gt.value(), out.gt_pred_cm2 = gt_pred.value();
  out.precision = precision.value(), out.recall = recall.value(), out.f_score = f_score.value();
  if (with_classes) out.miou = miou.value();
  return out;
}

nlohmann::json toJson(const CloudMetrics& m) {
  const auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  };
  return {{"cd_l2", number(m.cd_l2_cm2)},
          {"pred_gt", number(m.pred_gt_cm2)},
          {"gt_pred", number(m.gt_pred_cm2)},
          {"f_score", number(m.f_score)},
          {"precision", number(m.precision)},
          {"recall", number(m.recall)},
          {"miou", m.miou ? number(*m.miou) : nlohmann::json()}};
}

int countObjects(const std::vector<Eigen::Vector3d>& points, double tolerance_m, int min_points) {
  if (points.empty()) return 0;
  return static_cast<int>(
      euclideanClusters(toPclCloud(points, points.front()), tolerance_m, min_points).size());
}

}  // namespace gprmap::complete
