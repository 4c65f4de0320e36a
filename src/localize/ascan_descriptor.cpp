#include "gprmap/localize/ascan_descriptor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "gprmap/core/error.h"
#include "gprmap/core/units.h"
#include "gprmap/proc/filters.h"

namespace gprmap::localize {

void AscanDescriptorOptions::validate() const {
  if (length < 16 || length > 65536)
    throw ConfigError(fmt::format("descriptor length must be 16..65536, got {}", length));
  if (!(gate_ns >= 0.0)) throw ConfigError("descriptor gate must be >= 0 ns");
  if (!(window_ns >= 0.0)) throw ConfigError("descriptor window must be >= 0 ns");
  if (!(dewow_window_ns >= 0.0)) throw ConfigError("dewow window must be >= 0 ns");
}

Radargram conditionedForDescriptors(const Radargram& line, double dewow_window_ns) {
  Radargram rg = line;
  proc::removeDc(rg);
  proc::DewowOptions dewow;
  const double period_ns = line.antenna().frequency_hz ? 1e9 / *line.antenna().frequency_hz : 2.0;
  dewow.window_ns = dewow_window_ns > 0.0 ? dewow_window_ns : 1.5 * period_ns;
  proc::dewow(rg, dewow);
  return rg;
}

AscanDescriptors correlationDescriptors(const Radargram& line, double time_zero_s,
                                        const AscanDescriptorOptions& options,
                                        const std::string& what) {
  options.validate();
  const Radargram rg = conditionedForDescriptors(line, options.dewow_window_ns);
  const double dt = rg.dt_s();
  const double start_s = time_zero_s + units::nsToS(options.gate_ns);
  // The window to the end of the trace is rounded down to a tenth of a nanosecond, so that lines
  // of the same settings get the same kind however their time zero was picked.
  const double end_s =
      options.window_ns > 0.0
          ? start_s + units::nsToS(options.window_ns)
          : start_s +
                units::nsToS(std::floor(10.0 * units::sToNs(rg.timeZero_s() + rg.timeWindow_s() -
                                                            dt - start_s)) /
                             10.0);
  const double first = (start_s - rg.timeZero_s()) / dt, last = (end_s - rg.timeZero_s()) / dt;
  const double overrun = options.window_ns > 0.0 ? units::nsToS(kWindowOverrun_ns) / dt : 0.0;
  if (!(first >= 0.0) || !(last <= static_cast<double>(rg.samples()) - 1.0 + overrun) ||
      !(last - first >= 8.0)) {
    throw FormatError(fmt::format(
        "{}: the descriptor window {:.2f}..{:.2f} ns does not fit the trace's {:.2f}..{:.2f} ns",
        what, units::sToNs(start_s), units::sToNs(end_s), units::sToNs(rg.timeZero_s()),
        units::sToNs(rg.timeZero_s() + rg.timeWindow_s())));
  }
  AscanDescriptors result;
  result.kind = fmt::format("ncc-ascan/1 gate_ns={:.2f} window_ns={:.2f} length={} gain={:.2f}",
                            options.gate_ns, units::sToNs(end_s - start_s), options.length,
                            options.gain_power);
  std::vector<std::vector<float>>& out = result.vectors;
  out.resize(rg.traces());
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    const float* x = rg.trace(t);
    std::vector<float>& d = out[t];
    d.resize(static_cast<std::size_t>(options.length));
    double mean = 0.0;
    for (int i = 0; i < options.length; ++i) {
      const double s = std::min(first + (last - first) * i / (options.length - 1),
                                static_cast<double>(rg.samples() - 1));  // an overrun: the last
      const auto s0 = static_cast<std::size_t>(s);
      const std::size_t s1 = std::min(s0 + 1, rg.samples() - 1);
      const double w = s - static_cast<double>(s0);
      const double value = (1.0 - w) * x[s0] + w * x[s1];
      const double t_ns = units::sToNs(rg.timeZero_s() + s * dt - time_zero_s);
      d[static_cast<std::size_t>(i)] =
          static_cast<float>(value * std::pow(std::max(t_ns, 0.0), options.gain_power));
      mean += d[static_cast<std::size_t>(i)];
    }
    mean /= options.length;
    double norm = 0.0;
    for (float& v : d) {
      v = static_cast<float>(v - mean);
      norm += double(v) * v;
    }
    norm = std::sqrt(norm);
    if (norm > 0.0)
      for (float& v : d) v = static_cast<float>(v / norm);
  }
  return result;
}

std::optional<double> descriptorWindow_ns(const std::string& kind) {
  constexpr const char* kKey = "window_ns=";
  const std::size_t at = kind.find(kKey);
  if (at == std::string::npos) return std::nullopt;
  const char* begin = kind.c_str() + at + std::strlen(kKey);
  char* end = nullptr;
  const double window = std::strtod(begin, &end);
  if (end == begin || !(window > 0.0) || !std::isfinite(window)) return std::nullopt;
  return window;
}

double bestCorrelation(const std::vector<float>& a, const std::vector<float>& b, int max_lag) {
  const int n = static_cast<int>(std::min(a.size(), b.size()));
  double best = -1.0;
  for (int lag = -max_lag; lag <= max_lag; ++lag) {
    double sum = 0.0;
    const int lo = std::max(0, -lag), hi = std::min(n, n - lag);
    for (int i = lo; i < hi; ++i)
      sum += double(a[static_cast<std::size_t>(i)]) * b[static_cast<std::size_t>(i + lag)];
    best = std::max(best, sum);
  }
  return best;
}

}  // namespace gprmap::localize
