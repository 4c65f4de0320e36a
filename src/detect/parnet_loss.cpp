#include "parnet_loss.h"

#include <cmath>

#include "parnet_model.h"

namespace gprmap::detect::parnet {
namespace {

constexpr float kAnchorRatio = 4.0f;
/// Objectness target of a positive: (1 - share) + share * IoU (YOLOv5's "gr"). With the whole
/// target on the IoU, early boxes' small IoUs teach the network low objectness everywhere.
constexpr double kIouShare = 0.5;
constexpr std::array<double, kLevels> kObjectnessBalance = {4.0, 1.0, 0.4};

/// IoU of boxes given as centre and size (n x 2 each).
torch::Tensor iouCentreSize(const torch::Tensor& c1, const torch::Tensor& s1,
                            const torch::Tensor& c2, const torch::Tensor& s2) {
  const auto lo = torch::max(c1 - s1 / 2, c2 - s2 / 2);
  const auto hi = torch::min(c1 + s1 / 2, c2 + s2 / 2);
  const auto wh = (hi - lo).clamp_min(0);
  const auto inter = wh.select(1, 0) * wh.select(1, 1);
  const auto uni = s1.select(1, 0) * s1.select(1, 1) + s2.select(1, 0) * s2.select(1, 1) - inter;
  return inter / (uni + 1e-9);
}

/// Coefficients (a, b, c) of y = a x^2 + b x + c through three points (n x 3 x 2), with the
/// x differences kept at least 0.05 from zero.
torch::Tensor parabolaCoefficients(const torch::Tensor& p) {
  const auto x = p.select(2, 0), y = p.select(2, 1);
  const auto safe = [](const torch::Tensor& d) {
    return torch::where(d >= 0, d.clamp_min(0.05), d.clamp_max(-0.05));
  };
  const auto x0 = x.select(1, 0), x1 = x.select(1, 1), x2 = x.select(1, 2);
  const auto y0 = y.select(1, 0), y1 = y.select(1, 1), y2 = y.select(1, 2);
  const auto f01 = (y1 - y0) / safe(x1 - x0);
  const auto f12 = (y2 - y1) / safe(x2 - x1);
  const auto a = ((f12 - f01) / safe(x2 - x0)).clamp(-50, 50);
  const auto b = (f01 - a * (x0 + x1)).clamp(-50, 50);
  const auto c = (y0 - a * x0 * x0 - b * x0).clamp(-50, 50);
  return torch::stack({a, b, c}, 1);
}

struct LevelTargets {
  std::vector<int64_t> image, anchor, row, col;
  std::vector<float> box;        // n x 4: centre offset from the cell corner, size (grid units)
  std::vector<float> keypoints;  // n x 3 x 2, relative to the cell corner (grid units)
  std::vector<float> visible;    // n x 3
  std::vector<float> anchor_wh;  // n x 2 (grid units)
};

LevelTargets assign(int level, int64_t rows, int64_t cols,
                    const std::vector<std::vector<Target>>& targets) {
  LevelTargets out;
  const float s = static_cast<float>(kStrides[level]);
  for (std::size_t b = 0; b < targets.size(); ++b) {
    for (const Target& t : targets[b]) {
      const float gu = t.cu / s, gv = t.cv / s, gw = t.w / s, gh = t.h / s;
      for (int a = 0; a < kAnchorsPerLevel; ++a) {
        const float aw = kAnchors_px[level][a][0] / s, ah = kAnchors_px[level][a][1] / s;
        const float rw = std::max(gw / aw, aw / gw), rh = std::max(gh / ah, ah / gh);
        if (!(std::max(rw, rh) < kAnchorRatio)) continue;
        const int64_t ci = static_cast<int64_t>(std::floor(gu));
        const int64_t cj = static_cast<int64_t>(std::floor(gv));
        const float fu = gu - float(ci), fv = gv - float(cj);
        const std::array<std::array<int64_t, 2>, 3> cells = {
            {{ci, cj}, {fu < 0.5f ? ci - 1 : ci + 1, cj}, {ci, fv < 0.5f ? cj - 1 : cj + 1}}};
        for (const auto& [i, j] : cells) {
          if (i < 0 || j < 0 || i >= cols || j >= rows) continue;
          out.image.push_back(static_cast<int64_t>(b));
          out.anchor.push_back(a);
          out.row.push_back(j);
          out.col.push_back(i);
          out.box.insert(out.box.end(), {gu - float(i), gv - float(j), gw, gh});
          for (const Keypoint_px& k : t.keypoints) {
            out.keypoints.insert(out.keypoints.end(), {k.u / s - float(i), k.v / s - float(j)});
            out.visible.push_back(k.visible ? 1.0f : 0.0f);
          }
          out.anchor_wh.insert(out.anchor_wh.end(), {aw, ah});
        }
      }
    }
  }
  return out;
}

torch::Tensor fromVector(std::vector<float>& v, std::vector<int64_t> shape) {
  return torch::from_blob(v.data(), shape, torch::kFloat32).clone();
}
torch::Tensor fromIndex(std::vector<int64_t>& v) {
  return torch::from_blob(v.data(), {static_cast<int64_t>(v.size())}, torch::kInt64).clone();
}

}  // namespace

Loss computeLoss(const std::vector<torch::Tensor>& outputs,
                 const std::vector<std::vector<Target>>& targets, const LossWeights& weights) {
  Loss loss;
  loss.box = torch::zeros({});
  loss.objectness = torch::zeros({});
  loss.keypoints = torch::zeros({});
  loss.parabola = torch::zeros({});
  for (int l = 0; l < kLevels; ++l) {
    const torch::Tensor& out = outputs[l];  // N x A x H x W x K
    LevelTargets lt = assign(l, out.size(2), out.size(3), targets);
    torch::Tensor objectness_target = torch::zeros_like(out.select(4, 0));
    const int64_t n = static_cast<int64_t>(lt.image.size());
    if (n > 0) {
      const auto bi = fromIndex(lt.image), ai = fromIndex(lt.anchor), ri = fromIndex(lt.row),
                 ci = fromIndex(lt.col);
      const torch::Tensor p = out.index({bi, ai, ri, ci});  // n x K
      const torch::Tensor tbox = fromVector(lt.box, {n, 4});
      const torch::Tensor anchor = fromVector(lt.anchor_wh, {n, 2});
      const torch::Tensor pxy = torch::sigmoid(p.slice(1, 1, 3)) * 2 - 0.5;
      const torch::Tensor pwh = (torch::sigmoid(p.slice(1, 3, 5)) * 2).pow(2) * anchor;
      const torch::Tensor iou = iouCentreSize(pxy, pwh, tbox.slice(1, 0, 2), tbox.slice(1, 2, 4));
      loss.box = loss.box + (1 - iou).mean();
      objectness_target.index_put_({bi, ai, ri, ci},
                                   (1.0 - kIouShare) + kIouShare * iou.detach().clamp_min(0));

      const torch::Tensor tk = fromVector(lt.keypoints, {n, 3, 2});
      const torch::Tensor vis = fromVector(lt.visible, {n, 3});
      const torch::Tensor a3 = anchor.unsqueeze(1);  // n x 1 x 2
      const torch::Tensor pk = (torch::sigmoid(p.slice(1, 5, 11).view({n, 3, 2})) * 4 - 2) * a3;
      const torch::Tensor d2 = ((pk - tk) / a3).pow(2).sum(2);  // n x 3
      loss.keypoints = loss.keypoints + (d2 * vis).sum() / vis.sum().clamp_min(1);

      const torch::Tensor all_visible = (vis.sum(1) > 2.5);
      if (all_visible.any().item<bool>()) {
        const torch::Tensor apex = tk.select(1, 1).unsqueeze(1);
        const torch::Tensor pc = parabolaCoefficients(((pk - apex) / a3).index({all_visible}));
        const torch::Tensor tc = parabolaCoefficients(((tk - apex) / a3).index({all_visible}));
        loss.parabola = loss.parabola + (pc - tc).abs().mean();
      }
    }
    loss.objectness =
        loss.objectness + kObjectnessBalance[l] * torch::binary_cross_entropy_with_logits(
                                                      out.select(4, 0), objectness_target);
  }
  const double batch = static_cast<double>(targets.size());
  loss.total = batch * (weights.box * loss.box + weights.objectness * loss.objectness +
                        weights.keypoints * loss.keypoints + weights.parabola * loss.parabola);
  return loss;
}

}  // namespace gprmap::detect::parnet
