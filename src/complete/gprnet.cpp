#include "gprmap/complete/gprnet.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include "apex_lines.h"
#include "gprmap/complete/corroboration.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/options.h"
#include "gprmap/core/random.h"
#include "gprmap/nn/checkpoint.h"
#include "gprmap/nn/shipped_weights.h"
#include "gprmap/nn/threads.h"
#include "gprnet_model.h"
#include "patching.h"

namespace gprmap::complete {
namespace {

constexpr int kCellsPerBatch = 32;

using CellKey = std::pair<std::int64_t, std::int64_t>;

CellKey cellOf(double x, double y) {
  return {static_cast<std::int64_t>(std::floor(x / kCell_m)),
          static_cast<std::int64_t>(std::floor(y / kCell_m))};
}

/// The network's run for one output cell: the crop centred on it.
struct CellJob {
  PatchFrame frame;
  std::vector<std::size_t> members;  ///< indices of the crop's points
  /// Indices of the points within kCore_m of the cell: where its apex lines are fitted.
  std::vector<std::size_t> neighbourhood;
  std::vector<std::size_t> slots;  ///< kInputPoints indices into members
};

/// One point per kDenseVoxel_m cube: the centroid, the class most of its points have, their mean
/// confidence.
DenseCloud thinned(const DenseCloud& in) {
  struct Voxel {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double confidence = 0.0;
    int count = 0;
    std::array<int, kClassCount> votes{};
  };
  std::map<std::array<std::int64_t, 3>, Voxel> voxels;
  for (std::size_t i = 0; i < in.size(); ++i) {
    std::array<std::int64_t, 3> key;
    for (int a = 0; a < 3; ++a)
      key[static_cast<std::size_t>(a)] =
          static_cast<std::int64_t>(std::floor(in.positions[i][a] / kDenseVoxel_m));
    Voxel& v = voxels[key];
    v.sum += in.positions[i];
    v.confidence += in.confidence[i];
    ++v.count;
    ++v.votes[std::min<std::size_t>(in.class_id[i], kClassCount - 1)];
  }
  DenseCloud out;
  for (const auto& [key, v] : voxels) {
    const auto best = std::max_element(v.votes.begin(), v.votes.end()) - v.votes.begin();
    out.add(v.sum / v.count, static_cast<std::uint8_t>(best),
            static_cast<float>(v.confidence / v.count));
  }
  return out;
}

}  // namespace

const char* variantName(GprNetVariant v) {
  switch (v) {
    case GprNetVariant::kFull:
      return "gprnet";
    case GprNetVariant::kNoTNet:
      return "no_tnet";
    case GprNetVariant::kNoSegmentation:
      return "no_seg";
    case GprNetVariant::kNoConcat:
      return "no_concat";
  }
  return "?";
}

GprNetVariant variantFromName(const std::string& name) {
  for (GprNetVariant v : {GprNetVariant::kFull, GprNetVariant::kNoTNet,
                          GprNetVariant::kNoSegmentation, GprNetVariant::kNoConcat})
    if (name == variantName(v)) return v;
  throw ConfigError(
      fmt::format("unknown GPRNet variant '{}' (known: gprnet, no_tnet, no_seg, no_concat)", name));
}

std::filesystem::path defaultGprNetWeights() { return nn::shippedWeights("gprnet.pt"); }

struct GprNet::Impl {
  gprnet::GprNetNet net{nullptr};
};

GprNet::GprNet(const std::filesystem::path& weights, int threads)
    : impl_(std::make_unique<Impl>()) {
  if (static_cast<int>(classList().size()) != kClassCount)
    throw ConfigError(fmt::format("GPRNet predicts {} classes but schemas/classes.json has {}",
                                  kClassCount, classList().size()));
  nn::setThreads(threads);
  const std::filesystem::path path = weights.empty() ? defaultGprNetWeights() : weights;
  const std::int64_t code = nn::readIntegerBuffer(path, "variant");
  if (code < 0 || code > 3)
    throw FormatError(fmt::format("{}: unknown GPRNet variant {}", path.string(), code));
  impl_->net = gprnet::GprNetNet(static_cast<GprNetVariant>(code));
  nn::loadModule(*impl_->net, path);
  impl_->net->eval();
}
GprNet::~GprNet() = default;
GprNet::GprNet(GprNet&&) noexcept = default;

GprNetVariant GprNet::variant() const { return impl_->net->variant(); }

DenseCloud GprNet::complete(const std::vector<SparseApex>& input, double support_radius_m,
                            double corroboration_radius_m) const {
  options::requirePositive("complete", "support_radius_m", support_radius_m);
  options::requireInRange("complete", "corroboration_radius_m", corroboration_radius_m, 0.0, 100.0);
  std::vector<Eigen::Vector3d> points;
  std::vector<double> ground;  // height of the ground surface above each apex
  for (const SparseApex& a : input) {
    if (!a.position.allFinite() || !std::isfinite(a.depth_m)) continue;
    points.push_back(a.position);
    ground.push_back(a.position.z() + a.depth_m);
  }
  DenseCloud out;
  if (points.empty()) return out;
  const std::vector<bool> alone = uncorroboratedPoints(points, corroboration_radius_m);
  const double alone_reach2 = kUncorroboratedExtent_m * kUncorroboratedExtent_m;

  // Every cell that an apex supports (its points lie within support_radius_m of an apex); a cell
  // farther than half a crop from every apex sees none of them, whatever the support radius.
  std::map<CellKey, std::vector<std::size_t>> buckets;
  std::set<CellKey> cells;
  const double reach_m = std::min(support_radius_m, 0.5 * kCrop_m);
  for (std::size_t i = 0; i < points.size(); ++i) {
    buckets[cellOf(points[i].x(), points[i].y())].push_back(i);
    const CellKey lo = cellOf(points[i].x() - reach_m, points[i].y() - reach_m);
    const CellKey hi = cellOf(points[i].x() + reach_m, points[i].y() + reach_m);
    for (std::int64_t a = lo.first; a <= hi.first; ++a)
      for (std::int64_t b = lo.second; b <= hi.second; ++b) cells.insert({a, b});
  }
  const double neighbourhood_half = 0.5 * kCell_m + kCore_m;
  const auto reach = static_cast<std::int64_t>(std::ceil(neighbourhood_half / kCell_m));
  std::vector<CellJob> jobs;
  for (const CellKey& key : cells) {
    CellJob job;
    job.frame.centre = {(static_cast<double>(key.first) + 0.5) * kCell_m,
                        (static_cast<double>(key.second) + 0.5) * kCell_m};
    for (std::int64_t di = -reach; di <= reach; ++di) {
      for (std::int64_t dj = -reach; dj <= reach; ++dj) {
        const auto it = buckets.find({key.first + di, key.second + dj});
        if (it == buckets.end()) continue;
        for (std::size_t i : it->second) {
          const Eigen::Vector3d q = job.frame.toLocal(points[i]);
          if (inSquare(q, neighbourhood_half / kNormalization_m)) job.neighbourhood.push_back(i);
          if (inSquare(q, kCropHalf)) job.members.push_back(i);
        }
      }
    }
    if (job.members.empty()) continue;
    double z = 0.0;
    for (std::size_t i : job.members) z += ground[i];
    job.frame.z_centre = z / static_cast<double>(job.members.size()) - kReferenceDepth_m;
    // The same slots for the same cell whatever else the cloud holds: a seed from the cell key.
    Rng rng(static_cast<std::uint64_t>(key.first) * 0x9E3779B97F4A7C15ULL ^
            static_cast<std::uint64_t>(key.second));
    job.slots = inputSlots(job.members.size(), gprnet::kInputPoints, rng);
    jobs.push_back(std::move(job));
  }
  const double keep_half = 0.5 * kCell_m / kNormalization_m;

  torch::NoGradGuard no_grad;
  const bool segmentation = variant() != GprNetVariant::kNoSegmentation;
  for (std::size_t start = 0; start < jobs.size(); start += kCellsPerBatch) {
    const std::size_t count = std::min<std::size_t>(kCellsPerBatch, jobs.size() - start);
    torch::Tensor batch = torch::empty({static_cast<long>(count), 3, gprnet::kInputPoints});
    auto acc = batch.accessor<float, 3>();
    for (std::size_t b = 0; b < count; ++b) {
      const CellJob& job = jobs[start + b];
      for (int s = 0; s < gprnet::kInputPoints; ++s) {
        const Eigen::Vector3d q =
            job.frame.toLocal(points[job.members[job.slots[static_cast<std::size_t>(s)]]]);
        for (int c = 0; c < 3; ++c) acc[static_cast<long>(b)][c][s] = static_cast<float>(q[c]);
      }
    }
    const gprnet::GprNetOutput result = impl_->net->forward(batch);
    const torch::Tensor fine = result.fine.contiguous();
    auto f = fine.accessor<float, 3>();
    torch::Tensor prob;
    if (segmentation) prob = torch::softmax(result.logits, 1).contiguous();
    for (std::size_t b = 0; b < count; ++b) {
      const CellJob& job = jobs[start + b];
      // Class and its probability per member, from the first slot that holds it.
      std::vector<int> member_class(job.members.size(), -1);
      std::vector<float> member_conf(job.members.size(), 1.0f);
      if (segmentation) {
        auto pa = prob.accessor<float, 3>();
        for (int s = 0; s < gprnet::kInputPoints; ++s) {
          const std::size_t m = job.slots[static_cast<std::size_t>(s)];
          if (member_class[m] >= 0) continue;
          int best = 0;
          for (int c = 1; c < kClassCount; ++c)
            if (pa[static_cast<long>(b)][c][s] > pa[static_cast<long>(b)][best][s]) best = c;
          member_class[m] = best;
          member_conf[m] = pa[static_cast<long>(b)][best][s];
        }
      }
      DenseCloud kept;
      for (int k = 0; k < gprnet::kFine; ++k) {
        const Eigen::Vector3d q(f[static_cast<long>(b)][k][0], f[static_cast<long>(b)][k][1],
                                f[static_cast<long>(b)][k][2]);
        if (!inSquare(q, keep_half)) continue;
        const Eigen::Vector3d p = job.frame.toWorld(q);
        std::size_t nearest = 0;
        double best = 1e300;
        for (std::size_t m = 0; m < job.members.size(); ++m) {
          if (segmentation && member_class[m] < 0) continue;  // not among the slots it saw
          const double d = (points[job.members[m]] - p).squaredNorm();
          if (d < best) best = d, nearest = m;
        }
        if (best > support_radius_m * support_radius_m) continue;  // no apex supports it
        if (alone[job.members[nearest]] && best > alone_reach2) continue;
        if (!segmentation) {
          kept.add(p, 0, 1.0f);
          continue;
        }
        const int c = member_class[nearest];
        if (c <= 0) continue;  // nearest to a false detection
        kept.add(p, static_cast<std::uint8_t>(c), member_conf[nearest]);
      }
      if (kept.size() == 0) continue;
      // The network sees no radius and may give two pipes side by side flanks that meet midway.
      // The lines come from the apexes near the cell alone (kCompletionReach_m).
      std::vector<Eigen::Vector3d> near;
      for (std::size_t m : job.neighbourhood) near.push_back(points[m]);
      clearGapsBetweenLines(kept, groupApexes(near, PrimitiveOptions{}).lines, near);
      for (std::size_t i = 0; i < kept.size(); ++i)
        out.add(kept.positions[i], kept.class_id[i], kept.confidence[i]);
    }
  }
  return thinned(out);
}

}  // namespace gprmap::complete
