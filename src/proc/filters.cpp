// Time-domain processing steps: time zero, dewow, DC and background removal, gains, trace
// interpolation.

#include "gprmap/proc/filters.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "gprmap/core/error.h"
#include "gprmap/core/options.h"

namespace gprmap::proc {
namespace {

/// Samples covering `ns` nanoseconds (at least 1).
/// Samples in `ns`, at least 1 and at most twice the trace (a longer window means the same).
int samplesFor(const Radargram& rg, double ns) {
  const double samples = std::min(ns * 1e-9 / rg.dt_s(), 2.0 * double(rg.samples()) + 1.0);
  return std::max(1, static_cast<int>(std::lround(samples)));
}

/// Time of sample s from time zero [ns].
double timeNs(const Radargram& rg, std::size_t s) {
  return (rg.timeZero_s() + static_cast<double>(s) * rg.dt_s()) * 1e9;
}

void applyGain(Radargram& rg, const std::function<double(double)>& gain_of_t_ns) {
  std::vector<float> gain(rg.samples());
  for (std::size_t s = 0; s < rg.samples(); ++s)
    gain[s] = static_cast<float>(gain_of_t_ns(timeNs(rg, s)));
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    float* tr = rg.trace(t);
    for (std::size_t s = 0; s < rg.samples(); ++s) tr[s] *= gain[s];
  }
}

std::vector<double> meanTrace(const Radargram& rg) {
  std::vector<double> m(rg.samples(), 0.0);
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    const float* tr = rg.trace(t);
    for (std::size_t s = 0; s < rg.samples(); ++s) m[s] += tr[s];
  }
  for (double& v : m) v /= static_cast<double>(rg.traces());
  return m;
}

}  // namespace

void TimeZeroOptions::validate() const {
  if (method != "first_break" && method != "peak") {
    throw ConfigError(
        fmt::format("time_zero.method must be 'first_break' or 'peak', got '{}'", method));
  }
  if (!(threshold > 0.0 && threshold <= 1.0)) {
    throw ConfigError(fmt::format("time_zero.threshold must be in (0, 1], got {}", threshold));
  }
  options::requireNonNegative("time_zero", "offset_ns", offset_ns);
}

std::size_t correctTimeZero(Radargram& rg, const TimeZeroOptions& o) {
  o.validate();
  const std::vector<double> m = meanTrace(rg);
  std::size_t peak = 0;
  for (std::size_t s = 1; s < m.size(); ++s) {
    if (std::fabs(m[s]) > std::fabs(m[peak])) peak = s;
  }
  std::size_t pick = peak;
  if (o.method == "first_break") {
    const double level = o.threshold * std::fabs(m[peak]);
    pick = 0;
    while (pick < peak && std::fabs(m[pick]) < level) ++pick;
  }
  const double zero_index = static_cast<double>(pick) - o.offset_ns * 1e-9 / rg.dt_s();
  const auto first = static_cast<std::size_t>(std::max(0.0, std::floor(zero_index)));
  Radargram out(rg.samples() - first, rg.traces(), rg.dt_s());
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    std::copy(rg.trace(t) + first, rg.trace(t) + rg.samples(), out.trace(t));
  }
  out.setTimeZero((static_cast<double>(first) - zero_index) * rg.dt_s());
  out.positions() = rg.positions();
  out.gnss() = rg.gnss();
  out.traceSpacing_m() = rg.traceSpacing_m();
  out.antenna() = rg.antenna();
  // A stated pulse departure moves with the cut; cut past, it is no longer on the axis.
  if (auto& departure = out.antenna().pulse_departure_s) {
    *departure -= static_cast<double>(first) * rg.dt_s();
    if (*departure < 0.0) departure.reset();
  }
  out.provenance() = rg.provenance();
  rg = std::move(out);
  return pick;
}

void DewowOptions::validate() const {
  options::requireNonNegative("dewow", "window_ns", window_ns);
}

void dewow(Radargram& rg, const DewowOptions& o) {
  o.validate();
  double window_ns = o.window_ns;
  if (window_ns == 0.0) {
    window_ns =
        rg.antenna().frequency_hz ? 2e9 / *rg.antenna().frequency_hz : rg.timeWindow_s() * 1e8;
  }
  const int half = samplesFor(rg, window_ns) / 2;
  const auto n = static_cast<int>(rg.samples());
  std::vector<double> prefix(rg.samples() + 1);
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    float* tr = rg.trace(t);
    prefix[0] = 0.0;
    for (int s = 0; s < n; ++s) prefix[s + 1] = prefix[s] + tr[s];
    for (int s = 0; s < n; ++s) {
      const int a = std::max(0, s - half), b = std::min(n, s + half + 1);
      tr[s] -= static_cast<float>((prefix[b] - prefix[a]) / (b - a));
    }
  }
}

void removeDc(Radargram& rg) {
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    float* tr = rg.trace(t);
    const double mean =
        std::accumulate(tr, tr + rg.samples(), 0.0) / static_cast<double>(rg.samples());
    for (std::size_t s = 0; s < rg.samples(); ++s) tr[s] -= static_cast<float>(mean);
  }
}

void BackgroundOptions::validate() const {
  options::requireNonNegative("background_removal", "window_traces", window_traces);
}

void removeBackground(Radargram& rg, const BackgroundOptions& o) {
  o.validate();
  const std::size_t n = rg.samples(), traces = rg.traces();
  if (o.window_traces == 0 || static_cast<std::size_t>(o.window_traces) >= traces) {
    const std::vector<double> m = meanTrace(rg);
    for (std::size_t t = 0; t < traces; ++t) {
      float* tr = rg.trace(t);
      for (std::size_t s = 0; s < n; ++s) tr[s] -= static_cast<float>(m[s]);
    }
    return;
  }
  // Centred moving window: a running sum over traces, kept in double.
  const Radargram in = rg;
  const auto half = static_cast<std::ptrdiff_t>(o.window_traces / 2);
  std::vector<double> sum(n, 0.0);
  std::ptrdiff_t lo = 0, hi = -1;  // traces currently in `sum`
  const auto nt = static_cast<std::ptrdiff_t>(traces);
  for (std::ptrdiff_t t = 0; t < nt; ++t) {
    const std::ptrdiff_t a = std::max<std::ptrdiff_t>(0, t - half);
    const std::ptrdiff_t b = std::min<std::ptrdiff_t>(nt - 1, t + half);
    while (hi < b) {
      ++hi;
      for (std::size_t s = 0; s < n; ++s) sum[s] += in.trace(hi)[s];
    }
    while (lo < a) {
      for (std::size_t s = 0; s < n; ++s) sum[s] -= in.trace(lo)[s];
      ++lo;
    }
    const double count = static_cast<double>(b - a + 1);
    float* tr = rg.trace(static_cast<std::size_t>(t));
    for (std::size_t s = 0; s < n; ++s) tr[s] -= static_cast<float>(sum[s] / count);
  }
}

void AgcOptions::validate() const { options::requirePositive("agc", "window_ns", window_ns); }

void agc(Radargram& rg, const AgcOptions& o) {
  o.validate();
  const int half = samplesFor(rg, o.window_ns) / 2;
  const auto n = static_cast<int>(rg.samples());
  std::vector<double> prefix(rg.samples() + 1);
  const double floor = 1e-9 * std::max(1.0f, rg.maxAbs());
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    float* tr = rg.trace(t);
    prefix[0] = 0.0;
    for (int s = 0; s < n; ++s) prefix[s + 1] = prefix[s] + static_cast<double>(tr[s]) * tr[s];
    for (int s = 0; s < n; ++s) {
      const int a = std::max(0, s - half), b = std::min(n, s + half + 1);
      const double rms = std::sqrt((prefix[b] - prefix[a]) / (b - a));
      tr[s] = static_cast<float>(tr[s] / (rms + floor));
    }
  }
}

void SecOptions::validate() const {
  options::requireNonNegative("sec_gain", "power", power);
  options::requireNonNegative("sec_gain", "alpha_per_ns", alpha_per_ns);
  options::requirePositive("sec_gain", "max_gain", max_gain);
}

void secGain(Radargram& rg, const SecOptions& o) {
  o.validate();
  applyGain(rg, [&](double t) {
    if (t <= 0.0) return 0.0;
    return std::min(o.max_gain, std::pow(t, o.power) * std::exp(o.alpha_per_ns * t));
  });
}

void TpowOptions::validate() const {
  options::requireInRange("tpow_gain", "power", power, 0.0, 10.0);
}

void tpowGain(Radargram& rg, const TpowOptions& o) {
  o.validate();
  applyGain(rg, [&](double t) { return t <= 0.0 ? 0.0 : std::pow(t, o.power); });
}

std::vector<double> traceDistances_m(const Radargram& rg, std::optional<double> fallback) {
  if (auto d = rg.alongLineDistances_m()) return *d;
  if (!fallback || !(*fallback > 0.0)) {
    throw ConfigError(
        fmt::format("{}: the line has no trace positions or spacing; give trace_spacing_m",
                    rg.provenance().source_path));
  }
  std::vector<double> d(rg.traces());
  for (std::size_t t = 0; t < rg.traces(); ++t) d[t] = static_cast<double>(t) * *fallback;
  return d;
}

void InterpolationOptions::validate() const {
  options::requirePositive("interpolate_traces", "spacing_m", spacing_m);
}

void interpolateTraces(Radargram& rg, const InterpolationOptions& o) {
  o.validate();
  const std::vector<double> d = traceDistances_m(rg);
  if (rg.traces() < 2) return;
  const double length = d.back() - d.front();
  const auto count = static_cast<std::size_t>(std::floor(length / o.spacing_m + 1e-9)) + 1;
  if (count > 10'000'000)
    throw ConfigError(fmt::format("interpolate_traces: {} traces is too many", count));
  Radargram out(rg.samples(), count, rg.dt_s());
  out.setTimeZero(rg.timeZero_s());
  std::size_t k = 0;
  for (std::size_t j = 0; j < count; ++j) {
    const double x = d.front() + static_cast<double>(j) * o.spacing_m;
    while (k + 2 < d.size() && d[k + 1] <= x) ++k;
    const double span = d[k + 1] - d[k];
    const double w = span > 0.0 ? std::clamp((x - d[k]) / span, 0.0, 1.0) : 0.0;
    const float* a = rg.trace(k);
    const float* b = rg.trace(k + 1);
    float* dst = out.trace(j);
    for (std::size_t s = 0; s < rg.samples(); ++s)
      dst[s] = static_cast<float>((1.0 - w) * a[s] + w * b[s]);
    if (!rg.positions().empty()) {
      const TracePosition& pa = rg.positions()[k];
      const TracePosition& pb = rg.positions()[k + 1];
      out.positions().push_back(
          {pa.tx_m + w * (pb.tx_m - pa.tx_m), pa.rx_m + w * (pb.rx_m - pa.rx_m)});
    }
    if (!rg.gnss().empty()) {
      GnssFix f = rg.gnss()[k];
      const GnssFix& g = rg.gnss()[k + 1];
      f.latitude_deg += w * (g.latitude_deg - f.latitude_deg);
      f.longitude_deg += w * (g.longitude_deg - f.longitude_deg);
      f.height_m += w * (g.height_m - f.height_m);
      out.gnss().push_back(f);
    }
  }
  out.traceSpacing_m() = o.spacing_m;
  out.antenna() = rg.antenna();
  out.provenance() = rg.provenance();
  rg = std::move(out);
}

}  // namespace gprmap::proc
