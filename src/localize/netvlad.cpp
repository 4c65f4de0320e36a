#include "gprmap/localize/netvlad.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "gprmap/core/error.h"
#include "gprmap/core/file_checksum.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/random.h"
#include "gprmap/core/units.h"
#include "gprmap/nn/checkpoint.h"
#include "gprmap/nn/shipped_weights.h"
#include "gprmap/nn/threads.h"
#include "gprmap/proc/migration.h"
#include "netvlad_model.h"

namespace gprmap::localize {
namespace {

constexpr double kImageVelocity_m_per_ns = 0.1;
constexpr double kGate_ns = 1.5;       // as the correlation descriptor: past the ground reflection
constexpr double kHalfWidth_m = 0.15;  // lateral extent of the image either side of the trace

/// The images `index` names (empty: all of them) as an N x 1 x depth x width batch.
torch::Tensor batchOf(const std::vector<std::vector<float>>& images,
                      const std::vector<std::size_t>& index) {
  const std::size_t count = index.empty() ? images.size() : index.size();
  torch::Tensor t =
      torch::empty({static_cast<long>(count), 1, netvlad::kImageDepth, netvlad::kImageWidth});
  float* p = t.data_ptr<float>();
  const std::size_t n = netvlad::kImageDepth * netvlad::kImageWidth;
  for (std::size_t i = 0; i < count; ++i) {
    const std::vector<float>& image = images[index.empty() ? i : index[i]];
    std::copy(image.begin(), image.end(), p + i * n);
  }
  return t;
}

// Runs of `run_length` consecutive anchors of one line (consecutive places less than
// kRunStep_m apart), as many as fill the batch; the last run is cut short to fit.
constexpr double kRunStep_m = 0.2;
std::vector<std::size_t> batchIndex(const NetVladTrainingSet& data, const NetVladTrainingOptions& o,
                                    Rng& rng) {
  std::vector<std::size_t> index;
  const int n = static_cast<int>(data.anchors.size());
  while (index.size() < static_cast<std::size_t>(o.batch)) {
    const int length = std::min(o.run_length, o.batch - static_cast<int>(index.size()));
    for (int attempt = 0;; ++attempt) {
      const auto s = static_cast<std::size_t>(rng.integer(0, n - length));
      bool one_line = true;
      for (int k = 1; k < length && one_line; ++k)
        one_line = (data.positions[s + k] - data.positions[s + k - 1]).norm() < kRunStep_m;
      if (one_line || attempt == 100) {
        for (int k = 0; k < length; ++k) index.push_back(s + static_cast<std::size_t>(k));
        break;
      }
    }
  }
  return index;
}

/// The positives of a batch imaged with fresh noise and a fresh time shift.
std::vector<std::vector<float>> freshPositives(const NetVladTrainingSet& data,
                                               const std::vector<std::size_t>& index,
                                               double max_time_shift_ns, Rng& rng) {
  std::vector<std::vector<float>> images;
  for (std::size_t i : index) {
    Radargram noisy = data.positives[i];
    for (float& v : noisy.data()) v += static_cast<float>(data.positive_noise[i] * rng.normal());
    const double shift_s = max_time_shift_ns > 0.0
                               ? units::nsToS(rng.uniform(-max_time_shift_ns, max_time_shift_ns))
                               : 0.0;
    images.push_back(std::move(
        backProjectionImages(noisy, data.time_zero_s + shift_s, "training positive").images.at(0)));
  }
  return images;
}

}  // namespace

std::filesystem::path defaultNetVladWeights() { return nn::shippedWeights("netvlad.pt"); }

AscanImages backProjectionImages(const Radargram& line, double time_zero_s, const std::string& what,
                                 std::optional<double> window_ns) {
  const Radargram rg = conditionedForDescriptors(line);
  const double start_ns = units::sToNs(rg.timeZero_s() - time_zero_s);
  const double record_end_ns = start_ns + units::sToNs(rg.timeWindow_s() - rg.dt_s());
  const double end_ns = window_ns ? kGate_ns + *window_ns : std::floor(10.0 * record_end_ns) / 10.0;
  if (!(start_ns <= kGate_ns) || !(end_ns - kGate_ns >= 2.0) ||
      !(end_ns <= record_end_ns + kWindowOverrun_ns)) {
    throw FormatError(fmt::format(
        "{}: the record runs {:.4g}..{:.4g} ns from time zero {:.4g} ns; the descriptor's image "
        "needs {:.4g} ns to {} (check the time zero)",
        what, start_ns, record_end_ns, units::sToNs(time_zero_s), kGate_ns,
        window_ns ? fmt::format("{:.4g} ns", end_ns)
                  : fmt::format("at least {:.4g} ns", kGate_ns + 2.0)));
  }
  proc::BackProjectionGrid grid;
  grid.nx = netvlad::kImageWidth;
  grid.nz = netvlad::kImageDepth;
  grid.dx_m = 2.0 * kHalfWidth_m / (grid.nx - 1);
  grid.x0_m = -kHalfWidth_m;
  grid.z0_m = kImageVelocity_m_per_ns * kGate_ns / 2.0;
  grid.dz_m = (kImageVelocity_m_per_ns * end_ns / 2.0 - grid.z0_m) / (grid.nz - 1);
  AscanImages out;
  out.kind = fmt::format("netvlad/2 gate_ns={:.2f} window_ns={:.2f} image={}x{} v=0.1", kGate_ns,
                         end_ns - kGate_ns, netvlad::kImageDepth, netvlad::kImageWidth);
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    Radargram one = rg.tracesCopy(t, 1);
    one.setTimeZero(rg.timeZero_s() - time_zero_s);
    const Eigen::MatrixXf image =
        proc::backProjectionImage(one, kImageVelocity_m_per_ns, grid, 1.0);
    std::vector<float> v(static_cast<std::size_t>(grid.nz * grid.nx));
    double mean = 0.0, sq = 0.0;
    for (int iz = 0; iz < grid.nz; ++iz) {
      const double z = grid.z0_m + iz * grid.dz_m;
      for (int ix = 0; ix < grid.nx; ++ix) {
        const double value = image(iz, ix) * z;  // depth gain, as the correlation's time gain
        v[static_cast<std::size_t>(iz * grid.nx + ix)] = static_cast<float>(value);
        mean += value;
        sq += value * value;
      }
    }
    const double n = static_cast<double>(v.size());
    mean /= n;
    const double sd = std::sqrt(std::max(sq / n - mean * mean, 1e-30));
    for (float& x : v) x = static_cast<float>((x - mean) / sd);
    out.images.push_back(std::move(v));
  }
  return out;
}

struct NetVladDescriptor::Impl {
  netvlad::NetVladNet net;
  std::string weights_checksum;  ///< in the descriptors' kind: other weights, other descriptors
};

NetVladDescriptor::NetVladDescriptor(const std::filesystem::path& weights, int threads)
    : impl_(std::make_unique<Impl>()) {
  nn::setThreads(threads);
  const std::filesystem::path path = weights.empty() ? defaultNetVladWeights() : weights;
  nn::loadModule(*impl_->net, path);
  impl_->weights_checksum = fileChecksum(path);
  impl_->net->eval();
}
NetVladDescriptor::~NetVladDescriptor() = default;
NetVladDescriptor::NetVladDescriptor(NetVladDescriptor&&) noexcept = default;

AscanDescriptors NetVladDescriptor::describeImages(const AscanImages& images) const {
  AscanDescriptors out;
  out.kind = images.kind + " weights=" + impl_->weights_checksum;
  torch::NoGradGuard no_grad;
  constexpr std::size_t kChunk = 256;
  for (std::size_t start = 0; start < images.images.size(); start += kChunk) {
    std::vector<std::size_t> index;
    for (std::size_t i = start; i < std::min(images.images.size(), start + kChunk); ++i)
      index.push_back(i);
    const torch::Tensor d = impl_->net->forward(batchOf(images.images, index)).contiguous();
    const float* p = d.data_ptr<float>();
    for (std::size_t i = 0; i < index.size(); ++i)
      out.vectors.emplace_back(p + i * netvlad::kDescriptor, p + (i + 1) * netvlad::kDescriptor);
  }
  return out;
}

AscanDescriptors NetVladDescriptor::describe(const Radargram& line, double time_zero_s,
                                             const std::string& what,
                                             std::optional<double> window_ns) const {
  return describeImages(backProjectionImages(line, time_zero_s, what, window_ns));
}

void NetVladTrainingOptions::validate() const {
  if (steps < 1) throw ConfigError("train netvlad: steps must be >= 1");
  if (batch < 4) throw ConfigError("train netvlad: batch must be >= 4");
  if (!(learning_rate > 0.0 && learning_rate <= 1.0))
    throw ConfigError("train netvlad: learning rate must be in (0, 1]");
  if (!(margin > 0.0)) throw ConfigError("train netvlad: margin must be > 0");
  if (run_length < 1 || run_length > batch)
    throw ConfigError("train netvlad: run length must be 1..batch");
  if (!(max_time_shift_ns >= 0.0 && max_time_shift_ns <= kGate_ns))
    throw ConfigError(fmt::format("train netvlad: time shift must be 0..{} ns", kGate_ns));
  if (output.empty()) throw ConfigError("train netvlad: no output path");
}

NetVladTrainingReport trainNetVlad(const NetVladTrainingSet& data,
                                   const NetVladTrainingOptions& o) {
  o.validate();
  if (data.anchors.size() < static_cast<std::size_t>(o.batch) ||
      data.anchors.size() != data.positives.size() ||
      data.positive_noise.size() != data.anchors.size() ||
      data.positions.size() != data.anchors.size()) {
    throw ConfigError(fmt::format("train netvlad: {} triplet anchors for batches of {}",
                                  data.anchors.size(), o.batch));
  }
  nn::setThreads(o.threads);
  torch::manual_seed(o.seed);
  Rng rng(o.seed);
  netvlad::NetVladNet net;
  net->train();
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(o.learning_rate));
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> losses;
  for (int step = 0; step < o.steps; ++step) {
    throwIfInterrupted("train netvlad");
    const std::vector<std::size_t> index = batchIndex(data, o, rng);
    const torch::Tensor a = net->forward(batchOf(data.anchors, index));
    const torch::Tensor p =
        net->forward(batchOf(freshPositives(data, index, o.max_time_shift_ns, rng), {}));
    const torch::Tensor similarity = torch::mm(a, p.t());  // B x B
    // Negatives: every other place of the batch farther than the exclusion distance.
    torch::Tensor allowed = torch::ones({o.batch, o.batch}, torch::kBool);
    for (int i = 0; i < o.batch; ++i) {
      for (int j = 0; j < o.batch; ++j) {
        const double d = (data.positions[index[static_cast<std::size_t>(i)]] -
                          data.positions[index[static_cast<std::size_t>(j)]])
                             .norm();
        if (d < o.negative_exclusion_m) allowed[i][j] = false;
      }
    }
    const torch::Tensor negatives = similarity.masked_fill(allowed.logical_not(), -2.0);
    const torch::Tensor hardest = std::get<0>(negatives.max(1));
    const torch::Tensor positive = similarity.diagonal();
    const torch::Tensor loss = torch::relu(o.margin - positive + hardest).mean();
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
    losses.push_back(loss.item<double>());
  }
  nn::saveModule(*net, o.output);
  NetVladTrainingReport r;
  r.steps = o.steps;
  const std::size_t w = std::min<std::size_t>(20, losses.size());
  for (std::size_t i = 0; i < w; ++i) {
    r.first_loss += losses[i] / w;
    r.last_loss += losses[losses.size() - 1 - i] / w;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace gprmap::localize
