#include "parnet_model.h"

#include <cmath>

namespace gprmap::detect::parnet {

ResidualImpl::ResidualImpl(int channels) {
  a_ = register_module("a", ConvBnAct(channels, channels, 3, 1));
  b_ = register_module("b", ConvBnAct(channels, channels, 3, 1));
}

torch::Tensor ResidualImpl::forward(const torch::Tensor& x) {
  return x + b_->forward(a_->forward(x));
}

ParNetImpl::ParNetImpl() : torch::nn::Module("ParNet") {
  stem_ = register_module(
      "stem", torch::nn::Sequential(ConvBnAct(kInputChannels, 16, 3, 1), ConvBnAct(16, 24, 3, 2),
                                    ConvBnAct(24, 32, 3, 2), Residual(32)));
  stage3_ = register_module("stage3", torch::nn::Sequential(ConvBnAct(32, 48, 3, 2), Residual(48)));
  stage4_ = register_module("stage4", torch::nn::Sequential(ConvBnAct(48, 64, 3, 2), Residual(64)));
  stage5_ = register_module("stage5", torch::nn::Sequential(ConvBnAct(64, 96, 3, 2), Residual(96),
                                                            ConvBnAct(96, 96, 3, 1)));
  lateral5_ = register_module("lateral5", ConvBnAct(96, 64, 1, 1));
  lateral4_ = register_module("lateral4", ConvBnAct(64, 48, 1, 1));
  smooth4_ = register_module("smooth4", ConvBnAct(64, 64, 3, 1));
  smooth3_ = register_module("smooth3", ConvBnAct(48, 48, 3, 1));
  const std::array<int, kLevels> channels = {48, 64, 96};
  for (int l = 0; l < kLevels; ++l) {
    heads_[l] = register_module(
        "head" + std::to_string(l),
        torch::nn::Conv2d(torch::nn::Conv2dOptions(channels[l], kAnchorsPerLevel * kOutputs, 1)));
    // Objectness starts low (about 8 objects per 640 x 640 image, as YOLOv5 initializes).
    torch::NoGradGuard no_grad;
    auto bias = heads_[l]->bias.view({kAnchorsPerLevel, kOutputs});
    const double cells = (512.0 / kStrides[l]) * (128.0 / kStrides[l]);
    bias.select(1, 0).fill_(std::log(4.0 / cells));
  }
}

std::vector<torch::Tensor> ParNetImpl::forward(const torch::Tensor& image) {
  const torch::Tensor c3 = stage3_->forward(stem_->forward(image));
  const torch::Tensor c4 = stage4_->forward(c3);
  const torch::Tensor c5 = stage5_->forward(c4);
  const auto up = [](const torch::Tensor& x, const torch::Tensor& like) {
    return torch::nn::functional::interpolate(
        x, torch::nn::functional::InterpolateFuncOptions()
               .size(std::vector<int64_t>{like.size(2), like.size(3)})
               .mode(torch::kNearest));
  };
  const torch::Tensor p5 = lateral5_->forward(c5);
  const torch::Tensor p4 = smooth4_->forward(c4 + up(p5, c4));
  const torch::Tensor p3 = smooth3_->forward(c3 + up(lateral4_->forward(p4), c3));
  const std::array<torch::Tensor, kLevels> features = {p3, p4, c5};
  std::vector<torch::Tensor> out;
  for (int l = 0; l < kLevels; ++l) {
    torch::Tensor y = heads_[l]->forward(features[l]);  // N x (A*K) x H x W
    const auto n = y.size(0), h = y.size(2), w = y.size(3);
    out.push_back(
        y.view({n, kAnchorsPerLevel, kOutputs, h, w}).permute({0, 1, 3, 4, 2}).contiguous());
  }
  return out;
}

}  // namespace gprmap::detect::parnet
