#pragma once
// The GPRNet network (private to complete; includes libtorch).
//
// Input: B x 3 x N points of one patch in normalized coordinates (patching.h).
// Encoder (PointNet): input T-Net (3 x 3), shared MLP (64, 64) -> feature T-Net (64 x 64) -> the
// N x 64 local features; shared MLP (128, 1024) and max-pooling -> the 1024 global vector.
// Segmentation decoder: [local 64 ; global 1024] = N x 1088 -> shared MLP (512, 512, 128) ->
// (128, m classes) logits per input point.
// Completion decoder (PF-Net kind): the code [global 1024 ; max-pooled 128-d segmentation
// features] through FC1 (1024), FC2 (512), FC3 (256); FC3 predicts kCoarse points, FC2 offsets
// that grow each into kGrown / kCoarse points, which with the N input points (PF-Net keeps its
// input beside the part it predicts) make the kMiddle points of the middle level. The fine level
// grows each grown middle point into kFinePerGrown points (a shared MLP over [FC1 feature ;
// point]) and each input point into kFinePerAnchor (a shared MLP over its own [local ; global ;
// point] feature, so that the surface near an apex comes from that apex): coarse to fine,
// kFine x 3.
//
// Ablations (the paper's), each its own architecture: kNoTNet (no T-Nets), kNoSegmentation (no
// segmentation decoder; the code is the global vector alone), kNoConcat (the segmentation decoder
// and the input points' growth see the local features only, without the global vector).

#include <torch/torch.h>

#include "gprmap/complete/gprnet.h"

namespace gprmap::complete::gprnet {

inline constexpr int kInputPoints = 64;
inline constexpr int kCoarse = 64, kMiddle = 192, kFine = 1024;
/// Middle-level points grown from the coarse ones; the rest of the level are the input points.
inline constexpr int kGrown = kMiddle - kInputPoints;
inline constexpr int kFinePerGrown = 4, kFinePerAnchor = 8;
static_assert(kGrown * kFinePerGrown + kInputPoints * kFinePerAnchor == kFine, "fine level size");
static_assert(kGrown > 0 && kGrown % kCoarse == 0, "the coarse points grow evenly");
inline constexpr int kGlobal = 1024, kLocal = 64, kSegHidden = 128;

class SharedMlpImpl : public torch::nn::Module {
 public:
  /// Conv1d(kernel 1) + BatchNorm + ReLU for every width in `widths` after `in`.
  SharedMlpImpl(int in, const std::vector<int>& widths, bool last_relu = true);
  torch::Tensor forward(torch::Tensor x);

 private:
  std::vector<torch::nn::Conv1d> convs_;
  std::vector<torch::nn::BatchNorm1d> norms_;
  bool last_relu_ = true;
};
TORCH_MODULE(SharedMlp);

/// The T-Net: a small PointNet regressing a k x k transform, initialized to the identity.
class TNetImpl : public torch::nn::Module {
 public:
  explicit TNetImpl(int k);
  /// B x k x N -> B x k x k.
  torch::Tensor forward(const torch::Tensor& x);

 private:
  int k_;
  SharedMlp mlp_{nullptr};
  torch::nn::Linear fc1_{nullptr}, fc2_{nullptr}, fc3_{nullptr};
  torch::nn::BatchNorm1d bn1_{nullptr}, bn2_{nullptr};
};
TORCH_MODULE(TNet);

struct GprNetOutput {
  torch::Tensor logits;                ///< B x m x N (undefined without the segmentation decoder)
  torch::Tensor coarse, middle, fine;  ///< B x kCoarse/kMiddle/kFine x 3
  torch::Tensor feature_transform;     ///< B x 64 x 64 (undefined without T-Nets)
};

class GprNetNetImpl : public torch::nn::Module {
 public:
  explicit GprNetNetImpl(GprNetVariant variant);
  /// B x 3 x N normalized points.
  GprNetOutput forward(const torch::Tensor& points);
  GprNetVariant variant() const { return variant_; }

 private:
  GprNetVariant variant_;
  TNet input_tnet_{nullptr}, feature_tnet_{nullptr};
  SharedMlp local_mlp_{nullptr}, global_mlp_{nullptr}, seg_mlp_{nullptr}, seg_head_{nullptr};
  torch::nn::Conv1d seg_out_{nullptr};
  torch::nn::Linear fc1_{nullptr}, fc2_{nullptr}, fc3_{nullptr};
  torch::nn::Linear coarse_{nullptr}, middle_{nullptr};
  SharedMlp fine_mlp_{nullptr}, anchor_mlp_{nullptr};
  torch::nn::Conv1d fine_out_{nullptr}, anchor_out_{nullptr};
  torch::Tensor variant_code_;  ///< buffer "variant": which architecture a weights file holds
};
TORCH_MODULE(GprNetNet);

/// Mean over the batch of the Chamfer distance with squared L2: mean nearest-neighbour squared
/// distance from a to b plus from b to a (B x P x 3, B x Q x 3).
torch::Tensor chamferL2(const torch::Tensor& a, const torch::Tensor& b);
/// The same with the distance itself (CD-L1 of the completion literature): mean nearest-neighbour
/// distance both ways. Less forgiving of a point that hedges between two surfaces.
torch::Tensor chamferL1(const torch::Tensor& a, const torch::Tensor& b);

/// The T-Net regularizer ||I - A A^T||_F^2, mean over the batch.
torch::Tensor orthogonalityLoss(const torch::Tensor& transform);

}  // namespace gprmap::complete::gprnet
