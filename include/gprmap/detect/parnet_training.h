#pragma once
/// \file
/// Training ParNet on labelled simulated lines (`gprmap train parnet`). Every step draws a batch
/// of lines (seeded), augments them (augmentation.h), prepares them as detection does, crops a
/// window of `crop_traces` image columns (traces at 2 cm and 800 MHz; bscan_prep.h) x 128 rows and
/// takes an Adam step on the loss of src/detect/parnet_loss.h; the learning rate follows a cosine
/// from `learning_rate` to 5 % of it. The weights are written atomically after every epoch and at
/// the end.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace gprmap::detect {

struct ParNetTrainingOptions {
  std::vector<std::filesystem::path> data;  ///< data set or survey folders
  std::filesystem::path output;             ///< weights file to write
  std::filesystem::path initial_weights;    ///< optional: continue from these
  int epochs = 20;
  int steps_per_epoch = 0;  ///< 0 = lines / batch
  int max_steps = 0;        ///< stop after this many steps (the schedule still spans all epochs)
  int batch = 16;
  int crop_traces = 128;
  double learning_rate = 2e-3;
  std::uint64_t seed = 1;
  int threads = 0;
  bool augment = true;
  /// Labels whose apex is fainter than this (label_contrast.h: the gained envelope in row RMS
  /// units) are left out of the targets: objects the data does not show. 0 keeps every label.
  double min_label_contrast = 0.0;
  /// Targets are the labels' near-apex parts (labelled_lines.h, nearApexPart) within this many
  /// periods of the line's dominant frequency; 0 = the labels as simulated (ends where the
  /// geometric amplitude falls off, often far below what the data shows).
  double label_moveout_periods = 3.0;
  void validate() const;
};

struct ParNetTrainingReport {
  std::size_t lines = 0, hyperbolas = 0;
  /// Lines left out because every sample is zero: a fast-mode line over a homogeneous soil with
  /// nothing beneath it records no signal at all.
  std::size_t silent_lines = 0;
  int steps = 0;
  std::vector<double> step_loss;   ///< total loss of every step
  std::vector<double> epoch_loss;  ///< mean total loss of every epoch
  double seconds = 0.0;
};

/// `log`, if given, receives one line per epoch.
ParNetTrainingReport trainParNet(const ParNetTrainingOptions& options,
                                 const std::function<void(const std::string&)>& log = {});

}  // namespace gprmap::detect
