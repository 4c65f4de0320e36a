#include "gprmap/detect/apex_classifier.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "apex_classifier_model.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/units.h"
#include "gprmap/nn/checkpoint.h"
#include "gprmap/nn/shipped_weights.h"
#include "gprmap/nn/threads.h"

namespace gprmap::detect {

ApexPatch apexPatch(const PreparedBscan& b, const ImagePoint& apex, double velocity_m_per_ns) {
  constexpr int kImageChannels = 2;
  ApexPatch patch;
  patch.values.assign(std::size_t(kPatchChannels) * kPatchRows * kPatchCols, 0.0f);
  const auto at = [&](int channel, int r, int c) -> float& {
    return patch.values[(std::size_t(channel) * kPatchRows + r) * kPatchCols + c];
  };
  const int row0 =
      static_cast<int>(std::lround(b.rowOfTime(units::nsToS(apex.time_ns)))) - kPatchRowsAbove;
  const int col0 = static_cast<int>(std::lround(b.columnOfTrace(apex.trace))) - kPatchCols / 2;
  const std::size_t plane = static_cast<std::size_t>(b.rows) * b.cols;
  for (int r = 0; r < kPatchRows; ++r) {
    const int row = row0 + r;
    if (row < 0 || row >= b.rows) continue;
    for (int c = 0; c < kPatchCols; ++c) {
      const int col = col0 + c;
      if (col < 0 || col >= b.cols) continue;
      const std::size_t i = static_cast<std::size_t>(row) * b.cols + col;
      for (int ch = 0; ch < kImageChannels; ++ch) at(ch, r, c) = b.image[ch * plane + i];
    }
  }
  // The point scatterer's curve, in rows below the apex's (fractional) row.
  const double t0_s = std::max(units::nsToS(apex.time_ns) - b.time_zero_s, b.row_dt_s);
  const double v_m_per_s = std::max(velocity_m_per_ns, 1e-3) * 1e9;
  const double column_m = b.column_traces * std::max(b.trace_spacing_m, 1e-6);
  const double apex_row = b.rowOfTime(units::nsToS(apex.time_ns)) - row0;
  for (int c = 0; c < kPatchCols; ++c) {
    const double x_m = (col0 + c - b.columnOfTrace(apex.trace)) * column_m;
    const double t_s = std::sqrt(t0_s * t0_s + std::pow(2.0 * x_m / v_m_per_s, 2));
    const double curve_row = apex_row + (t_s - t0_s) / b.row_dt_s;
    for (int r = 0; r < kPatchRows; ++r)
      at(kImageChannels, r, c) = static_cast<float>(std::exp(-std::pow(r - curve_row, 2)));
  }
  return patch;
}

std::size_t ClassConfusion::total() const {
  std::size_t n = 0;
  for (const auto& row : counts)
    for (std::size_t c : row) n += c;
  return n;
}

double ClassConfusion::accuracy() const {
  std::size_t right = 0;
  for (int k = 0; k < kApexClasses; ++k) right += counts[k][k];
  const std::size_t n = total();
  return n ? double(right) / double(n) : 0.0;
}

double ClassConfusion::pipeCableAccuracy() const {
  static const std::size_t pipe = classId("pipe") - 1, cable = classId("cable") - 1;
  const std::size_t right = counts[pipe][pipe] + counts[cable][cable];
  const std::size_t n = right + counts[pipe][cable] + counts[cable][pipe];
  return n ? double(right) / double(n) : 0.0;
}

nlohmann::json toJson(const ClassConfusion& c) {
  nlohmann::json rows = nlohmann::json::object();
  for (int t = 0; t < kApexClasses; ++t) {
    nlohmann::json row = nlohmann::json::object();
    for (int p = 0; p < kApexClasses; ++p) row[className(p + 1)] = c.counts[t][p];
    rows[className(t + 1)] = row;
  }
  return {{"classified", c.total()},
          {"accuracy", c.accuracy()},
          {"pipe_cable_accuracy", c.pipeCableAccuracy()},
          {"confusion", rows}};
}

std::size_t mostProbableIndex(const std::vector<float>& p) {
  return static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin());
}

std::filesystem::path defaultApexClassifierWeights() {
  return nn::shippedWeights("apex_classifier.pt");
}

struct ApexClassifier::Impl {
  apex::ApexNet net;
};

ApexClassifier::ApexClassifier(const std::filesystem::path& weights, int threads)
    : impl_(std::make_unique<Impl>()) {
  nn::setThreads(threads);
  nn::loadModule(*impl_->net, weights);
  impl_->net->eval();
}

ApexClassifier::~ApexClassifier() = default;
ApexClassifier::ApexClassifier(ApexClassifier&&) noexcept = default;
ApexClassifier& ApexClassifier::operator=(ApexClassifier&&) noexcept = default;

std::vector<std::array<float, kApexClasses>> ApexClassifier::classify(
    const std::vector<ApexPatch>& patches) const {
  std::vector<std::array<float, kApexClasses>> out(patches.size());
  if (patches.empty()) return out;
  torch::NoGradGuard no_grad;
  const torch::Tensor p =
      torch::softmax(impl_->net->forward(apex::patchBatch(patches)), 1).contiguous();
  const auto a = p.accessor<float, 2>();
  for (std::size_t i = 0; i < patches.size(); ++i)
    for (int k = 0; k < kApexClasses; ++k) out[i][k] = a[static_cast<int64_t>(i)][k];
  return out;
}

void ApexClassifier::classify(const PreparedBscan& bscan,
                              std::vector<Detection>& detections) const {
  std::vector<ApexPatch> patches;
  std::vector<Detection*> unclassed;
  for (Detection& d : detections)
    if (d.velocity_source != VelocitySource::kNone && d.class_probability.empty()) {
      patches.push_back(apexPatch(bscan, {d.apex_trace, d.apex_time_ns}, d.velocity_m_per_ns));
      unclassed.push_back(&d);
    }
  const auto probabilities = classify(patches);
  for (std::size_t i = 0; i < unclassed.size(); ++i)
    unclassed[i]->class_probability.assign(probabilities[i].begin(), probabilities[i].end());
}

}  // namespace gprmap::detect
