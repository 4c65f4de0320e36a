#pragma once
/// \file
/// Augmentation of labelled lines for training, so that a detector trained on simulated lines
/// transfers to data it was not trained on: noise, time gain, clutter, trace spacing and
/// time-zero jitter. Labels move with the data.

#include "gprmap/core/random.h"
#include "gprmap/detect/labelled_lines.h"

namespace gprmap::detect {

struct AugmentationOptions {
  double noise_probability = 0.7;
  double max_noise = 0.3;  ///< noise RMS up to this times the data's background-removed RMS
  double gain_probability = 0.5;
  double max_gain_power = 1.0;  ///< time gain (t / T)^p, |p| up to this
  double clutter_probability = 0.5;
  int max_clutter_events = 4;          ///< dipping linear reflectors (not hyperbolas)
  double decimate_probability = 0.25;  ///< keep every second trace (twice the spacing)
  double max_shift_periods = 3.0;      ///< time-zero jitter, either way
};

/// A randomly augmented copy of `line`; `frequency_hz` is the line's dominant frequency.
LabelledLine augmentLine(const LabelledLine& line, double frequency_hz,
                         const AugmentationOptions& options, Rng& rng);

}  // namespace gprmap::detect
