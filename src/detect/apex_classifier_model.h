#pragma once
// The apex classifier's network (private to detect; includes libtorch).
//
// Input: N x kPatchChannels x kPatchRows x kPatchCols (apex_classifier.h's patch). Four
// Conv-BN-ReLU blocks (16, 32, 48, 64 channels; the last three of stride 2) give 64 maps of 8 x 6;
// their average and maximum (128 values) go through a hidden layer of 64 (ReLU, dropout 0.2) to
// kApexClasses logits.

#include <torch/torch.h>

#include "gprmap/detect/apex_classifier.h"
#include "gprmap/nn/conv_block.h"

namespace gprmap::detect::apex {

class ApexNetImpl : public torch::nn::Module {
 public:
  ApexNetImpl();
  torch::Tensor forward(const torch::Tensor& patches);  ///< logits, N x kApexClasses

 private:
  torch::nn::Sequential features_{nullptr};
  torch::nn::Linear hidden_{nullptr}, out_{nullptr};
  torch::nn::Dropout dropout_{nullptr};
};
TORCH_MODULE(ApexNet);

/// Patches as one batch tensor.
torch::Tensor patchBatch(const std::vector<ApexPatch>& patches);

}  // namespace gprmap::detect::apex
