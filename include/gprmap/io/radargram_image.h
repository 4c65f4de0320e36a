#pragma once
/// \file
/// Radargram pictures: a grey-scale PNG with one column per trace (repeated to a readable width)
/// and one row per sample, zero amplitude mid-grey, positive white, negative black.

#include <filesystem>

#include "gprmap/core/radargram.h"

namespace gprmap::io {

struct RadargramImageOptions {
  /// Amplitudes are clipped at this percentile of |value| (100 = the maximum). Default 99.5: a few
  /// strong direct-wave samples should not leave the reflections invisible.
  double clip_percentile = 99.5;
  /// Traces are repeated so the picture is at least this wide [px].
  int min_width_px = 480;
  void validate() const;
};

/// Writes `radargram` as an 8-bit grey PNG, atomically. Throws IoError or ConfigError.
void writeRadargramPng(const Radargram& radargram, const std::filesystem::path& path,
                       const RadargramImageOptions& options = {});

}  // namespace gprmap::io
