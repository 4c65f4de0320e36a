#pragma once
// Small numeric helpers shared by detect's sources (private to detect).

#include <algorithm>
#include <vector>

namespace gprmap::detect {

/// Offset in [-0.5, 0.5] samples of the vertex of the parabola through (-1, before), (0, peak),
/// (1, after), for a peak that is a local maximum; 0 when the three do not curve down.
inline double parabolicPeakOffset(double before, double peak, double after) {
  const double denom = before - 2.0 * peak + after;
  return denom < 0 ? std::clamp(0.5 * (before - after) / denom, -0.5, 0.5) : 0.0;
}

/// The q-quantile (0..1) of `values`, linear between order statistics; 0 for none.
inline double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = q * double(values.size() - 1);
  const std::size_t k = static_cast<std::size_t>(pos);
  const std::size_t k1 = std::min(values.size() - 1, k + 1);
  return values[k] + (pos - double(k)) * (values[k1] - values[k]);
}

}  // namespace gprmap::detect
