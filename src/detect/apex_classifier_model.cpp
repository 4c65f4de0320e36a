#include "apex_classifier_model.h"

#include <algorithm>

namespace gprmap::detect::apex {

ApexNetImpl::ApexNetImpl() : torch::nn::Module("ApexNet") {
  const auto block = [](int in, int out, int stride) {
    return nn::ConvBnAct(in, out, 3, stride, nn::Activation::kRelu);
  };
  features_ = register_module("features",
                              torch::nn::Sequential(block(kPatchChannels, 16, 1), block(16, 32, 2),
                                                    block(32, 48, 2), block(48, 64, 2)));
  hidden_ = register_module("hidden", torch::nn::Linear(128, 64));
  out_ = register_module("out", torch::nn::Linear(64, kApexClasses));
  dropout_ = register_module("dropout", torch::nn::Dropout(0.2));
}

torch::Tensor ApexNetImpl::forward(const torch::Tensor& patches) {
  const torch::Tensor f = features_->forward(patches).flatten(2);  // N x 64 x (8 x 6)
  const torch::Tensor pooled = torch::cat({f.mean(2), std::get<0>(f.max(2))}, 1);
  return out_->forward(dropout_->forward(torch::relu(hidden_->forward(pooled))));
}

torch::Tensor patchBatch(const std::vector<ApexPatch>& patches) {
  const auto n = static_cast<int64_t>(patches.size());
  torch::Tensor t = torch::empty({n, kPatchChannels, kPatchRows, kPatchCols});
  float* data = t.data_ptr<float>();
  const std::size_t size = std::size_t(kPatchChannels) * kPatchRows * kPatchCols;
  for (std::size_t i = 0; i < patches.size(); ++i)
    std::copy(patches[i].values.begin(), patches[i].values.end(), data + i * size);
  return t;
}

}  // namespace gprmap::detect::apex
