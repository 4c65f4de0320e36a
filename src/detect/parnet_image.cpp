#include "parnet_image.h"

#include <algorithm>

#include "parnet_model.h"

namespace gprmap::detect::parnet {

PaddedImage padImage(const PreparedBscan& b, int row0, int rows, int col0, int cols) {
  const auto round_up = [](int v) {
    return (std::max(v, 1) + kSizeMultiple - 1) / kSizeMultiple * kSizeMultiple;
  };
  const int h = round_up(rows), w = round_up(cols);
  torch::Tensor t = torch::zeros({kInputChannels, h, w});
  auto a = t.accessor<float, 3>();
  const std::size_t plane = static_cast<std::size_t>(b.rows) * b.cols;
  for (int r = std::max(0, -row0); r < rows && row0 + r < b.rows; ++r)
    for (int c = std::max(0, -col0); c < cols && col0 + c < b.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(row0 + r) * b.cols + (col0 + c);
      for (int ch = 0; ch < kInputChannels; ++ch) a[ch][r][c] = b.image[ch * plane + i];
    }
  return {t};
}

std::vector<PixelCandidate> decode(const std::vector<torch::Tensor>& outputs, int64_t index,
                                   double score_threshold) {
  std::vector<PixelCandidate> out;
  for (int l = 0; l < kLevels; ++l) {
    const torch::Tensor s = torch::sigmoid(outputs[l][index]).contiguous();  // A x H x W x K
    const auto a = s.accessor<float, 4>();
    const double stride = kStrides[l];
    for (int64_t k = 0; k < s.size(0); ++k)
      for (int64_t j = 0; j < s.size(1); ++j)
        for (int64_t i = 0; i < s.size(2); ++i) {
          if (a[k][j][i][0] < score_threshold) continue;
          const double aw = kAnchors_px[l][k][0], ah = kAnchors_px[l][k][1];
          PixelCandidate c;
          c.score = a[k][j][i][0];
          c.cu = (2.0 * a[k][j][i][1] - 0.5 + double(i)) * stride;
          c.cv = (2.0 * a[k][j][i][2] - 0.5 + double(j)) * stride;
          c.w = std::pow(2.0 * a[k][j][i][3], 2) * aw;
          c.h = std::pow(2.0 * a[k][j][i][4], 2) * ah;
          for (int p = 0; p < 3; ++p) {
            c.keypoints[p][0] = (4.0 * a[k][j][i][5 + 2 * p] - 2.0) * aw + double(i) * stride;
            c.keypoints[p][1] = (4.0 * a[k][j][i][6 + 2 * p] - 2.0) * ah + double(j) * stride;
          }
          out.push_back(c);
        }
  }
  return out;
}

}  // namespace gprmap::detect::parnet
