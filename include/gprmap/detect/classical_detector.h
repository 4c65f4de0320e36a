#pragma once
/// \file
/// The classical, non-learned detector: column-connection clustering (in the manner of Dou et al.,
/// "Real-time hyperbola recognition and fitting in GPR data", 2017) of the thresholded, gained
/// envelope, followed by a least-squares hyperbola fit per cluster.
///
/// 1. In every trace, the local maxima of the gained envelope above `threshold` (row RMS units)
///    and of the envelope above `min_relative` of its maximum are reflection points.
/// 2. Points in neighbouring traces whose times differ by less than `link_periods` periods are
///    connected; each chain of connected points is a cluster.
/// 3. A cluster with several apexes (local minima of time, more than half a period deep) is split
///    at the latest point between them: crossing hyperbolas become separate clusters.
/// 4. A cluster spanning at least `min_traces` traces, rising by a fifth of a period or more on
/// both
///    sides of its earliest point (one side where the line ends), whose points a hyperbola fits
///    (free velocity, RMS residual under `max_rms_periods` periods) becomes a candidate, with the
///    cluster's ends and its earliest point as keypoints.

#include <vector>

#include "gprmap/detect/bscan_prep.h"
#include "gprmap/detect/detection.h"

namespace gprmap::detect {

struct ClassicalOptions {
  double threshold = 2.5;
  /// Points must also reach this fraction of the line's largest envelope value (keeps the time
  /// gain from turning numerical or late-time noise into reflections).
  double min_relative = 0.01;
  double link_periods = 0.5;
  int min_traces = 7;
  double max_rms_periods = 0.2;
  void validate() const;
};

std::vector<Candidate> detectClassical(const PreparedBscan& bscan, const ClassicalOptions& options);

}  // namespace gprmap::detect
