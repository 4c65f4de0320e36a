#pragma once
// ParNet's training targets and loss (private to detect; libtorch). Coordinates are image pixels
// (u = column + 0.5, v = row + 0.5).
//
// Assignment as YOLOv5: a target matches every anchor whose width and height ratios to it are
// within 4 either way, in the cell holding its box centre and the two nearest neighbour cells.
// Losses, as the paper: objectness BCE against the (detached) IoU of the predicted box (half and
// half with 1, YOLOv5's "gr"), box 1 - IoU, keypoint L2 in anchor units with visibility flags, and L1 on the coefficients (a, b, c) of
// the parabola through the three keypoints (in anchor units, relative to the labelled apex).

#include <torch/torch.h>

#include <array>
#include <vector>

namespace gprmap::detect::parnet {

struct Keypoint_px {
  float u = 0, v = 0;
  bool visible = false;
};

struct Target {
  float cu = 0, cv = 0, w = 0, h = 0;  ///< box centre and size
  std::array<Keypoint_px, 3> keypoints;
};

struct LossWeights {
  double box = 0.1, objectness = 1.0, keypoints = 0.2, parabola = 0.02;
};

struct Loss {
  torch::Tensor total, box, objectness, keypoints, parabola;
};

/// `outputs` as ParNet::forward returns them; `targets` one list per image of the batch.
Loss computeLoss(const std::vector<torch::Tensor>& outputs,
                 const std::vector<std::vector<Target>>& targets, const LossWeights& weights = {});

}  // namespace gprmap::detect::parnet
