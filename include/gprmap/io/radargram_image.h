#pragma once
/// \file
/// Radargram pictures as a practitioner expects them: the section in grey (zero amplitude
/// mid-grey, positive white, negative black, clipped at a percentile), a distance axis along the
/// top (metres when trace positions or spacing are known, else trace indices from 0), a two-way
/// time axis in ns on the left and, given a velocity, a depth axis in metres on the right.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/core/radargram.h"

namespace gprmap::io {

/// A point drawn over the section, in the radargram's own coordinates.
struct ImageMarker {
  enum class Kind { kApex, kEnd, kCurve };
  double trace = 0.0;   ///< fractional trace index
  double time_s = 0.0;  ///< on the radargram's time axis (timeZero_s() + sample * dt)
  Kind kind = Kind::kCurve;
  std::string label;  ///< written beside apexes
};

struct RadargramImageOptions {
  /// Amplitudes are clipped at this percentile of |value| (100 = the maximum). Default 99.5: a few
  /// strong direct-wave samples should not leave the reflections invisible.
  double clip_percentile = 99.5;
  /// Size of the section itself (the axes come on top) [px]; 0 = from the data, within
  /// [480, 1600] x [360, 900].
  int width_px = 0;
  int height_px = 0;
  /// Draw the axes, tick labels and title (false: the bare section, one pixel per sample).
  bool axes = true;
  /// Propagation velocity for the depth axis [m/ns]; none = no depth axis.
  std::optional<double> velocity_m_per_ns;
  /// Title above the picture; empty = the source file's name.
  std::string title;
  /// Keypoints and curves to draw (e.g. ground-truth hyperbolas); needs axes.
  std::vector<ImageMarker> markers;
  void validate() const;
};

/// Throws ConfigError unless `path` is named .png (what the writers below write); lets a long job
/// refuse a picture's name before its work.
void requirePngName(const std::filesystem::path& path);

/// Writes `radargram` as a PNG, atomically. Throws IoError or ConfigError.
void writeRadargramPng(const Radargram& radargram, const std::filesystem::path& path,
                       const RadargramImageOptions& options = {});

}  // namespace gprmap::io
