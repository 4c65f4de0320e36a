#pragma once
// Lines that recorded nothing (every sample zero; a fast-mode line with nothing beneath it), for
// the tests of how each command treats them.

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <vector>

#include "gprmap/detect/labelled_lines.h"
#include "gprmap/io/gprmax_output.h"

namespace gprmap::testing {

/// Zeroes every sample of every receiver's components in the gprMax output file `out`, in place.
inline void silenceGprMaxFile(const std::filesystem::path& out) {
  io::GprMaxOutput zeroed = io::readGprMaxOutput(out);
  for (auto& rx : zeroed.rxs)
    for (auto& [name, samples] : rx.components) std::fill(samples.begin(), samples.end(), 0.0f);
  io::writeGprMaxOutput(zeroed, out);
}

/// Zeroes the radargram of the first of `lines` with a labelled hyperbola and returns its index;
/// lines.size() (nothing zeroed) where none has one.
inline std::size_t silenceFirstLabelledLine(std::vector<detect::LabelledLine>& lines) {
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].hyperbolas.empty()) continue;
    std::fill(lines[k].radargram.data().begin(), lines[k].radargram.data().end(), 0.0f);
    return k;
  }
  return lines.size();
}

}  // namespace gprmap::testing
