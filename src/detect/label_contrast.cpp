#include "gprmap/detect/label_contrast.h"

#include <algorithm>
#include <cmath>

#include "gprmap/core/units.h"

namespace gprmap::detect {

double labelContrast(const PreparedBscan& b, const HyperbolaLabel& label) {
  const double dt = b.conditioned.dt_s();
  const long traces = static_cast<long>(b.conditioned.traces());
  const long samples = static_cast<long>(b.conditioned.samples());
  const long trace = std::lround(label.apex.trace);
  const long sample = std::lround(units::nsToS(label.apex.time_ns) / dt);
  const long half = std::max(1l, std::lround(0.5 / b.frequency_hz / dt));
  double best = 0.0;
  for (long t = std::max(0l, trace - 2); t <= std::min(traces - 1, trace + 2); ++t)
    for (long s = std::max(0l, sample - half); s <= std::min(samples - 1, sample + half); ++s)
      best = std::max(
          best, double(b.envelopeAt(static_cast<std::size_t>(s), static_cast<std::size_t>(t)) *
                       b.row_gain[static_cast<std::size_t>(s)]));
  return best;
}

}  // namespace gprmap::detect
