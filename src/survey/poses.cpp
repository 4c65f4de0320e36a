#include "gprmap/survey/poses.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gprmap/core/error.h"

namespace gprmap::survey {

void PoseOptions::validate() const {
  if (!lever_arm_B_m.allFinite()) throw ConfigError("lever arm must be finite");
  if (trace_interval_s && !(*trace_interval_s > 0.0 && std::isfinite(*trace_interval_s))) {
    throw ConfigError(fmt::format("trace interval must be > 0 s, got {}", *trace_interval_s));
  }
  if (!(end_tolerance_traces >= 0.0)) throw ConfigError("end tolerance must be >= 0 traces");
}

std::vector<Pose> posesPerTrace(const Trajectory& trajectory, std::size_t traces,
                                const PoseOptions& options, const std::string& what) {
  options.validate();
  const auto& samples = trajectory.samples;
  const std::string& src = trajectory.source;
  if (samples.size() < 2) {
    throw FormatError(fmt::format("{}: trajectory {} has {} sample(s), needs at least 2", what, src,
                                  samples.size()));
  }
  // Every sample's position on the trace axis.
  std::vector<double> key(samples.size());
  const bool by_trace = samples.front().trace.has_value();
  if (!by_trace && !options.trace_interval_s) {
    throw FormatError(fmt::format(
        "{}: trajectory {} is keyed by time only; give the time between traces", what, src));
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (by_trace) {
      key[i] = *samples[i].trace;
    } else {
      key[i] = (*samples[i].time_s - *samples.front().time_s) / *options.trace_interval_s;
    }
    if (i > 0 && !(key[i] > key[i - 1])) {
      throw FormatError(fmt::format("{}: trajectory {}: {} out of order at sample {} ({} after {})",
                                    what, src, by_trace ? "traces" : "timestamps", i,
                                    by_trace ? key[i] : *samples[i].time_s,
                                    by_trace ? key[i - 1] : *samples[i - 1].time_s));
    }
  }
  const double last = static_cast<double>(traces) - 1.0;
  if (key.front() > options.end_tolerance_traces ||
      key.back() < last - options.end_tolerance_traces) {
    throw FormatError(
        fmt::format("{}: trajectory {} covers traces {:.1f}..{:.1f}, shorter than the line's 0..{}",
                    what, src, key.front(), key.back(), traces - 1));
  }
  std::vector<Pose> poses(traces);
  std::size_t k = 0;
  for (std::size_t t = 0; t < traces; ++t) {
    const double x = static_cast<double>(t);
    while (k + 2 < key.size() && key[k + 1] < x) ++k;
    const double w = std::clamp((x - key[k]) / (key[k + 1] - key[k]), 0.0, 1.0);
    const TrajectorySample& a = samples[k];
    const TrajectorySample& b = samples[k + 1];
    Pose& p = poses[t];
    p.q_P_B = a.q_P_B.slerp(w, b.q_P_B).normalized();
    p.position_P = (1.0 - w) * a.position_P + w * b.position_P + p.q_P_B * options.lever_arm_B_m;
  }
  return poses;
}

}  // namespace gprmap::survey
