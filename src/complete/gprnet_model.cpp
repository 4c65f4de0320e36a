#include "gprnet_model.h"

#include <limits>
#include <vector>

namespace gprmap::complete::gprnet {

SharedMlpImpl::SharedMlpImpl(int in, const std::vector<int>& widths, bool last_relu)
    : last_relu_(last_relu) {
  int c = in;
  for (std::size_t i = 0; i < widths.size(); ++i) {
    convs_.push_back(register_module("conv" + std::to_string(i),
                                     torch::nn::Conv1d(torch::nn::Conv1dOptions(c, widths[i], 1))));
    norms_.push_back(register_module("bn" + std::to_string(i), torch::nn::BatchNorm1d(widths[i])));
    c = widths[i];
  }
}

torch::Tensor SharedMlpImpl::forward(torch::Tensor x) {
  for (std::size_t i = 0; i < convs_.size(); ++i) {
    x = norms_[i](convs_[i](x));
    if (last_relu_ || i + 1 < convs_.size()) x = torch::relu(x);
  }
  return x;
}

TNetImpl::TNetImpl(int k) : k_(k) {
  mlp_ = register_module("mlp", SharedMlp(k, std::vector<int>{64, 128, 1024}));
  fc1_ = register_module("fc1", torch::nn::Linear(1024, 512));
  fc2_ = register_module("fc2", torch::nn::Linear(512, 256));
  fc3_ = register_module("fc3", torch::nn::Linear(256, k * k));
  bn1_ = register_module("bn1", torch::nn::BatchNorm1d(512));
  bn2_ = register_module("bn2", torch::nn::BatchNorm1d(256));
  torch::NoGradGuard no_grad;  // start as the identity
  fc3_->weight.zero_();
  fc3_->bias.zero_();
}

torch::Tensor TNetImpl::forward(const torch::Tensor& x) {
  torch::Tensor g = std::get<0>(mlp_(x).max(2));
  g = torch::relu(bn2_(fc2_(torch::relu(bn1_(fc1_(g))))));
  const torch::Tensor eye = torch::eye(k_, x.options()).unsqueeze(0);
  return fc3_(g).view({-1, k_, k_}) + eye;
}

GprNetNetImpl::GprNetNetImpl(GprNetVariant variant) : variant_(variant) {
  const bool tnets = variant != GprNetVariant::kNoTNet;
  const bool segmentation = variant != GprNetVariant::kNoSegmentation;
  if (tnets) {
    input_tnet_ = register_module("input_tnet", TNet(3));
    feature_tnet_ = register_module("feature_tnet", TNet(kLocal));
  }
  local_mlp_ = register_module("local_mlp", SharedMlp(3, std::vector<int>{64, kLocal}));
  global_mlp_ = register_module("global_mlp", SharedMlp(kLocal, std::vector<int>{128, kGlobal},
                                                        /*last_relu=*/false));
  int code = kGlobal;
  if (segmentation) {
    const int seg_in = variant == GprNetVariant::kNoConcat ? kLocal : kLocal + kGlobal;
    seg_mlp_ =
        register_module("seg_mlp", SharedMlp(seg_in, std::vector<int>{512, 512, kSegHidden}));
    seg_head_ = register_module("seg_head", SharedMlp(kSegHidden, std::vector<int>{128}));
    seg_out_ = register_module("seg_out",
                               torch::nn::Conv1d(torch::nn::Conv1dOptions(128, kClassCount, 1)));
    code += kSegHidden;
  }
  fc1_ = register_module("fc1", torch::nn::Linear(code, 1024));
  fc2_ = register_module("fc2", torch::nn::Linear(1024, 512));
  fc3_ = register_module("fc3", torch::nn::Linear(512, 256));
  coarse_ = register_module("coarse", torch::nn::Linear(256, kCoarse * 3));
  middle_ = register_module("middle", torch::nn::Linear(512, kGrown * 3));
  fine_mlp_ = register_module("fine_mlp", SharedMlp(1024 + 3, std::vector<int>{128, 64}));
  fine_out_ = register_module(
      "fine_out", torch::nn::Conv1d(torch::nn::Conv1dOptions(64, kFinePerGrown * 3, 1)));
  // The no-concatenation ablation keeps local and global apart here too.
  const int anchor_in = (variant == GprNetVariant::kNoConcat ? kLocal : kLocal + kGlobal) + 3;
  anchor_mlp_ = register_module("anchor_mlp", SharedMlp(anchor_in, std::vector<int>{256, 128}));
  anchor_out_ = register_module(
      "anchor_out", torch::nn::Conv1d(torch::nn::Conv1dOptions(128, kFinePerAnchor * 3, 1)));
  variant_code_ = register_buffer(
      "variant", torch::full({1}, static_cast<std::int64_t>(variant), torch::kInt64));
}

GprNetOutput GprNetNetImpl::forward(const torch::Tensor& points) {
  GprNetOutput out;
  const auto b = points.size(0), n = points.size(2);
  torch::Tensor x = points;
  if (input_tnet_) x = torch::bmm(input_tnet_(x).transpose(1, 2), x);
  torch::Tensor local = local_mlp_(x);  // B x 64 x N
  if (feature_tnet_) {
    out.feature_transform = feature_tnet_(local);
    local = torch::bmm(out.feature_transform.transpose(1, 2), local);
  }
  const torch::Tensor global = std::get<0>(global_mlp_(local).max(2));  // B x 1024
  torch::Tensor code = global;
  if (seg_mlp_) {
    const torch::Tensor seg_in =
        variant_ == GprNetVariant::kNoConcat
            ? local
            : torch::cat({local, global.unsqueeze(2).expand({b, kGlobal, n})}, 1);
    const torch::Tensor hidden = seg_mlp_(seg_in);  // B x 128 x N
    out.logits = seg_out_(seg_head_(hidden));
    code = torch::cat({global, std::get<0>(hidden.max(2))}, 1);
  }
  const torch::Tensor f1 = torch::relu(fc1_(code));
  const torch::Tensor f2 = torch::relu(fc2_(f1));
  const torch::Tensor f3 = torch::relu(fc3_(f2));
  out.coarse = coarse_(f3).view({b, kCoarse, 3});
  const torch::Tensor grow2 = middle_(f2).view({b, kCoarse, kGrown / kCoarse, 3});
  // The middle level: the coarse points grown, and the input points themselves (PF-Net keeps the
  // input beside the part it predicts); the fine level grows both.
  out.middle = torch::cat(
      {(out.coarse.unsqueeze(2) + grow2).reshape({b, kGrown, 3}), points.transpose(1, 2)}, 1);
  const torch::Tensor grown = out.middle.narrow(1, 0, kGrown);  // B x kGrown x 3
  const torch::Tensor fine_in =
      torch::cat({f1.unsqueeze(2).expand({b, 1024, kGrown}), grown.transpose(1, 2)}, 1);
  const torch::Tensor grow3 =
      fine_out_(fine_mlp_(fine_in)).transpose(1, 2).reshape({b, kGrown, kFinePerGrown, 3});
  // Each input point grows its own share from its own feature: [local ; global ; point]
  // ([local ; point] without the concatenation).
  const torch::Tensor anchor_in =
      variant_ == GprNetVariant::kNoConcat
          ? torch::cat({local, points}, 1)
          : torch::cat({local, global.unsqueeze(2).expand({b, kGlobal, n}), points}, 1);
  const torch::Tensor grow_anchor =
      anchor_out_(anchor_mlp_(anchor_in)).transpose(1, 2).reshape({b, n, kFinePerAnchor, 3});
  out.fine = torch::cat(
      {(grown.unsqueeze(2) + grow3).reshape({b, kGrown * kFinePerGrown, 3}),
       (points.transpose(1, 2).unsqueeze(2) + grow_anchor).reshape({b, n * kFinePerAnchor, 3})},
      1);
  return out;
}

namespace {

/// Index of the nearest b point for every a point (B x P x 3, B x Q x 3 -> B x P), by brute force
/// outside autograd: 12x faster than a distance matrix through bmm and min, and the gradient of
/// the loss through the gathered neighbours is the same.
torch::Tensor nearestIndex(const torch::Tensor& a_in, const torch::Tensor& b_in) {
  const torch::Tensor a = a_in.detach().to(torch::kFloat32).contiguous();
  const torch::Tensor b = b_in.detach().to(torch::kFloat32).contiguous();
  const std::int64_t batch = a.size(0), p_count = a.size(1), q_count = b.size(1);
  torch::Tensor out = torch::empty({batch, p_count}, torch::kInt64);
  const float* pa = a.data_ptr<float>();
  const float* pb = b.data_ptr<float>();
  std::int64_t* po = out.data_ptr<std::int64_t>();
  std::vector<float> bx(static_cast<std::size_t>(q_count)), by(bx.size()), bz(bx.size());
  for (std::int64_t n = 0; n < batch; ++n) {
    for (std::int64_t q = 0; q < q_count; ++q) {
      const float* v = pb + (n * q_count + q) * 3;
      bx[static_cast<std::size_t>(q)] = v[0], by[static_cast<std::size_t>(q)] = v[1],
      bz[static_cast<std::size_t>(q)] = v[2];
    }
    for (std::int64_t p = 0; p < p_count; ++p) {
      const float* v = pa + (n * p_count + p) * 3;
      float best = std::numeric_limits<float>::max();
      std::int64_t arg = 0;
      for (std::size_t q = 0; q < bx.size(); ++q) {
        const float dx = bx[q] - v[0], dy = by[q] - v[1], dz = bz[q] - v[2];
        const float d = dx * dx + dy * dy + dz * dz;
        if (d < best) best = d, arg = static_cast<std::int64_t>(q);
      }
      po[n * p_count + p] = arg;
    }
  }
  return out;
}

/// Squared distance of each point of a to its nearest point of b (B x P).
torch::Tensor squaredDistanceToNearest(const torch::Tensor& a, const torch::Tensor& b) {
  const torch::Tensor nearest = b.gather(1, nearestIndex(a, b).unsqueeze(2).expand({-1, -1, 3}));
  return (a - nearest).pow(2).sum(2);
}

}  // namespace

torch::Tensor chamferL2(const torch::Tensor& a, const torch::Tensor& b) {
  return squaredDistanceToNearest(a, b).mean() + squaredDistanceToNearest(b, a).mean();
}

torch::Tensor chamferL1(const torch::Tensor& a, const torch::Tensor& b) {
  // The small constant keeps the square root's gradient finite where two points coincide.
  constexpr double kEpsilon = 1e-12;
  return squaredDistanceToNearest(a, b).add(kEpsilon).sqrt().mean() +
         squaredDistanceToNearest(b, a).add(kEpsilon).sqrt().mean();
}

torch::Tensor orthogonalityLoss(const torch::Tensor& transform) {
  const auto k = transform.size(1);
  const torch::Tensor eye = torch::eye(k, transform.options()).unsqueeze(0);
  return (eye - torch::bmm(transform, transform.transpose(1, 2))).pow(2).sum({1, 2}).mean();
}

}  // namespace gprmap::complete::gprnet
