#include "gprmap/detect/parnet.h"

#include "gprmap/core/options.h"
#include "gprmap/core/units.h"
#include "gprmap/nn/checkpoint.h"
#include "gprmap/nn/shipped_weights.h"
#include "gprmap/nn/threads.h"
#include "parnet_image.h"
#include "parnet_model.h"

namespace gprmap::detect {

void ParNetOptions::validate() const {
  options::requireInRange("parnet", "score_threshold", score_threshold, 0.0, 1.0);
  options::requireInRange("parnet", "nms_iou", nms_iou, 0.0, 1.0);
  options::requireInRange("parnet", "threads", threads, 0, 1024);
}

std::filesystem::path defaultParNetWeights() { return nn::shippedWeights("parnet.pt"); }

struct ParNetDetector::Impl {
  parnet::ParNet net;
  ParNetOptions options;
};

ParNetDetector::ParNetDetector(const std::filesystem::path& weights, const ParNetOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = options;
  nn::setThreads(options.threads);
  nn::loadModule(*impl_->net, weights);
  impl_->net->eval();
}

ParNetDetector::~ParNetDetector() = default;
ParNetDetector::ParNetDetector(ParNetDetector&&) noexcept = default;
ParNetDetector& ParNetDetector::operator=(ParNetDetector&&) noexcept = default;

std::vector<Candidate> ParNetDetector::detect(const PreparedBscan& b) const {
  torch::NoGradGuard no_grad;
  const parnet::PaddedImage padded = parnet::padImage(b, 0, b.rows, 0, b.cols);
  const std::vector<torch::Tensor> outputs = impl_->net->forward(padded.tensor.unsqueeze(0));
  std::vector<Candidate> candidates;
  const double last_trace = double(b.conditioned.traces()) - 1.0;
  const auto trace = [&](double u) { return b.traceOfColumn(u - 0.5); };
  const auto time_ns = [&](double v) { return units::sToNs(b.timeOfRow(v - 0.5)); };
  for (const parnet::PixelCandidate& p :
       parnet::decode(outputs, 0, impl_->options.score_threshold)) {
    Candidate c;
    c.score = p.score;
    c.box = {std::max(0.0, trace(p.cu - p.w / 2)), std::min(last_trace, trace(p.cu + p.w / 2)),
             time_ns(p.cv - p.h / 2), time_ns(p.cv + p.h / 2)};
    for (int k = 0; k < 3; ++k)
      c.keypoints[k] = {trace(p.keypoints[k][0]), time_ns(p.keypoints[k][1])};
    if (c.apex().trace < -0.5 || c.apex().trace > last_trace + 0.5) continue;
    candidates.push_back(c);
  }
  std::vector<Candidate> kept = suppressOverlaps(std::move(candidates), impl_->options.nms_iou);
  // Boxes reported within the record (a box may reach past its last sample; the suppression above
  // compared them as the network drew them).
  for (Candidate& c : kept) {
    c.box.time_min_ns = std::max(c.box.time_min_ns, time_ns(0.5));
    c.box.time_max_ns = std::min(c.box.time_max_ns, time_ns(double(b.rows) - 0.5));
  }
  return kept;
}

}  // namespace gprmap::detect
