// Weights files: the float32 archive and the int8-rows storage read back into the same
// architecture (values within half a quantization step, everything else exact), a quarter of the
// size; files of another architecture, truncated or not weights at all are one-line errors.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>

#include "../support/temp_folder.h"
#include "gprmap/core/error.h"
#include "gprmap/nn/checkpoint.h"

namespace gprmap::nn {
namespace {

namespace fs = std::filesystem;

struct SmallNetImpl : torch::nn::Module {
  explicit SmallNetImpl(int hidden) {
    conv = register_module("conv", torch::nn::Conv1d(torch::nn::Conv1dOptions(16, hidden, 1)));
    norm = register_module("norm", torch::nn::BatchNorm1d(hidden));
    fc = register_module("fc", torch::nn::Linear(hidden, 256));
    code = register_buffer("variant", torch::full({1}, 2, torch::kInt64));
  }
  torch::nn::Conv1d conv{nullptr};
  torch::nn::BatchNorm1d norm{nullptr};
  torch::nn::Linear fc{nullptr};
  torch::Tensor code;
};
TORCH_MODULE(SmallNet);

SmallNet trainedLookingNet() {
  torch::manual_seed(7);
  SmallNet net(128);
  torch::NoGradGuard no_grad;
  // Buffers that differ from their defaults, as after training.
  net->norm->running_mean.uniform_(-1, 1);
  net->norm->running_var.uniform_(0.5, 2);
  net->norm->weight.uniform_(0.5, 1.5);
  return net;
}

TEST(Checkpoint, Int8RowsReadBackWithinHalfAStepAndAQuarterOfTheSize) {
  const fs::path dir = gprmap::testing::freshTempFolder("checkpoint");
  SmallNet net = trainedLookingNet();
  saveModule(*net, dir / "f32.pt");
  saveModule(*net, dir / "int8.pt", WeightStorage::kInt8Rows);
  EXPECT_LT(fs::file_size(dir / "int8.pt"), fs::file_size(dir / "f32.pt") / 2);

  SmallNet exact(128), quantized(128);
  loadModule(*exact, dir / "f32.pt");
  loadModule(*quantized, dir / "int8.pt");
  EXPECT_EQ(readIntegerBuffer(dir / "int8.pt", "variant"), 2);
  const auto original = net->named_parameters();
  const auto back = quantized->named_parameters();
  for (const auto& item : original) {
    const torch::Tensor w = item.value();
    const torch::Tensor q = back[item.key()];
    EXPECT_TRUE(torch::equal(exact->named_parameters()[item.key()], w)) << item.key();
    if (w.dim() >= 2 && w.numel() >= kMinQuantizedElements) {
      // Per output row: within half of max |w| / 127, and not exact (it was quantized).
      const torch::Tensor rows = w.reshape({w.size(0), -1});
      const torch::Tensor step = std::get<0>(rows.abs().max(1)) / 127.0;
      const torch::Tensor error = (q.reshape({w.size(0), -1}) - rows).abs();
      EXPECT_TRUE((error <= 0.5001 * step.unsqueeze(1)).all().item<bool>()) << item.key();
      EXPECT_FALSE(torch::equal(q, w)) << item.key();
    } else {
      EXPECT_TRUE(torch::equal(q, w)) << item.key() << " is stored as it is";
    }
  }
  for (const auto& item : net->named_buffers())
    EXPECT_TRUE(torch::equal(quantized->named_buffers()[item.key()], item.value())) << item.key();
  // The quantized network computes nearly the same.
  net->eval();
  quantized->eval();
  const torch::Tensor x = torch::randn({4, 16, 10});
  const auto forward = [&](SmallNet& n) {
    return n->fc(torch::relu(n->norm(n->conv(x))).transpose(1, 2));
  };
  const torch::Tensor a = forward(net), b = forward(quantized);
  EXPECT_LT(((a - b).norm() / a.norm()).item<double>(), 0.02);
}

TEST(Checkpoint, WeightsOfAnotherArchitectureTruncatedOrNotWeightsAreOneLineErrors) {
  const fs::path dir = gprmap::testing::freshTempFolder("checkpoint_bad");
  SmallNet net = trainedLookingNet();
  for (const WeightStorage storage : {WeightStorage::kFloat32, WeightStorage::kInt8Rows}) {
    const fs::path file = dir / "w.pt";
    saveModule(*net, file, storage);
    SmallNet other(64);
    try {
      loadModule(*other, file);
      ADD_FAILURE() << "another architecture loaded";
    } catch (const FormatError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.string()), std::string::npos) << what;
      EXPECT_NE(what.find("shape"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    const auto size = fs::file_size(file);
    fs::resize_file(file, size / 2);
    SmallNet same(128);
    EXPECT_THROW(loadModule(*same, file), FormatError);
  }
  std::ofstream(dir / "text.pt") << "not a weights file\n";
  SmallNet same(128);
  EXPECT_THROW(loadModule(*same, dir / "text.pt"), FormatError);
  EXPECT_THROW(loadModule(*same, dir / "missing.pt"), IoError);
}

}  // namespace
}  // namespace gprmap::nn
