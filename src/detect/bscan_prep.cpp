#include "gprmap/detect/bscan_prep.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <optional>
#include <utility>
#include <vector>

#include "gprmap/core/error.h"
#include "gprmap/core/geodesy.h"
#include "gprmap/core/options.h"
#include "gprmap/core/units.h"
#include "gprmap/proc/filters.h"
#include "numeric.h"

namespace gprmap::detect {
namespace {

/// The traces' distances along the line from their GNSS fixes (one a trace), each step the
/// horizontal distance between consecutive fixes in the first fix's east-north-up frame; none
/// when the fixes are missing, not one a trace, or all at one place.
std::optional<std::vector<double>> distancesAlongGnssFixes(const Radargram& rg) {
  const std::vector<GnssFix>& fixes = rg.gnss();
  if (fixes.size() != rg.traces() || fixes.size() < 2) return std::nullopt;
  const auto geodetic = [](const GnssFix& f) {
    return Geodetic{f.latitude_deg, f.longitude_deg, f.height_m};
  };
  const Geodetic origin = geodetic(fixes.front());
  std::vector<double> d(fixes.size(), 0.0);
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (std::size_t t = 1; t < fixes.size(); ++t) {
    const Eigen::Vector3d p = geodeticToEnu(origin, geodetic(fixes[t]));
    d[t] = d[t - 1] + (p - previous).head<2>().norm();
    previous = p;
  }
  if (!(d.back() > 0.0) || !std::isfinite(d.back())) return std::nullopt;
  return d;
}

constexpr std::size_t kMinTraces = 8;
constexpr std::size_t kMinSamples = 16;
constexpr float kImageScale = 0.25f;

void checkUsable(const Radargram& rg, const std::string& what) {
  if (rg.traces() < kMinTraces || rg.samples() < kMinSamples)
    throw FormatError(fmt::format(
        "{}: {} traces x {} samples is too small to detect hyperbolas (need at least {} x {})",
        what, rg.traces(), rg.samples(), kMinTraces, kMinSamples));
  rg.requireFiniteSamples(what);
  if (!hasSignal(rg)) throw FormatError(fmt::format("{}: every sample is zero (no signal)", what));
}

/// Subtracts, at every sample, the interquartile mean over the traces (the mean of the middle
/// half of the values): robust to a hyperbola like the median, smooth in time like the mean.
void removeRobustMeanTrace(Radargram& rg) {
  std::vector<float> row(rg.traces());
  const std::size_t lo = rg.traces() / 4, hi = rg.traces() - rg.traces() / 4;
  for (std::size_t s = 0; s < rg.samples(); ++s) {
    for (std::size_t t = 0; t < rg.traces(); ++t) row[t] = rg.at(s, t);
    std::sort(row.begin(), row.end());
    double sum = 0.0;
    for (std::size_t k = lo; k < hi; ++k) sum += row[k];
    const float background = static_cast<float>(sum / double(hi - lo));
    for (std::size_t t = 0; t < rg.traces(); ++t) rg.at(s, t) -= background;
  }
}

/// The gain of every time row: the inverse of its RMS across traces, smoothed over `window`
/// samples, limited to 1000 (60 dB) times the loudest row's.
std::vector<float> rowGains(const Radargram& rg, std::size_t window) {
  const std::size_t n = rg.samples();
  std::vector<double> power(n, 0.0);
  for (std::size_t t = 0; t < rg.traces(); ++t)
    for (std::size_t s = 0; s < n; ++s) power[s] += double(rg.at(s, t)) * rg.at(s, t);
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t s = 0; s < n; ++s) prefix[s + 1] = prefix[s] + power[s];
  std::vector<double> rms(n);
  double peak = 0.0;
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t lo = s >= window / 2 ? s - window / 2 : 0;
    const std::size_t hi = std::min(n, s + window / 2 + 1);
    rms[s] = std::sqrt((prefix[hi] - prefix[lo]) / double((hi - lo) * rg.traces()));
    peak = std::max(peak, rms[s]);
  }
  const double floor = std::max(peak * 1e-3, 1e-30);
  std::vector<float> gain(n);
  for (std::size_t s = 0; s < n; ++s) gain[s] = static_cast<float>(1.0 / std::max(rms[s], floor));
  return gain;
}

}  // namespace

double directWaveTimeZero_s(const Radargram& raw, double offset_m) {
  Radargram mean(raw.samples(), 1, raw.dt_s());
  for (std::size_t t = 0; t < raw.traces(); ++t)
    for (std::size_t s = 0; s < raw.samples(); ++s)
      mean.at(s, 0) += raw.at(s, t) / static_cast<float>(raw.traces());
  proc::removeDc(mean);
  proc::envelope(mean);
  const float* e = mean.trace(0);
  const float peak = *std::max_element(e, e + mean.samples());
  std::size_t s = 0;
  while (s + 1 < mean.samples() && e[s] < 0.5f * peak) ++s;
  while (s + 1 < mean.samples() && e[s + 1] > e[s]) ++s;
  // Sub-sample peak by a parabola through the neighbours.
  const double frac =
      s > 0 && s + 1 < mean.samples() ? parabolicPeakOffset(e[s - 1], e[s], e[s + 1]) : 0.0;
  return (s + frac) * raw.dt_s() - offset_m / units::kSpeedOfLight_m_per_s;
}

std::optional<std::vector<double>> fileAlongLineDistances_m(const Radargram& raw) {
  if (auto own = raw.alongLineDistances_m()) return own;
  return distancesAlongGnssFixes(raw);  // a MALA line with its COR fixes
}

double medianSpacing(const std::vector<double>& x) {
  std::vector<double> d;
  for (std::size_t i = 1; i < x.size(); ++i) d.push_back(std::abs(x[i] - x[i - 1]));
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

void BscanPrepOptions::validate() const {
  if (trace_spacing_m)
    options::requireInRange("detect", "trace_spacing_m", *trace_spacing_m, 1e-5, 100.0);
  if (frequency_hz) options::requirePositive("detect", "frequency_hz", *frequency_hz);
  if (offset_m) options::requireNonNegative("detect", "offset_m", *offset_m);
  options::requireInRange("detect", "antenna_height_m", antenna_height_m, 0.0, 10.0);
  options::requireInRange("detect", "rows_per_period", rows_per_period, 2.0, 64.0);
  options::requireInRange("detect", "pick_lag_periods", pick_lag_periods, 0.0, 1.0);
  options::requireNonNegative("detect", "column_spacing_m_mhz", column_spacing_m_mhz);
}

double distanceAtTrace(const std::vector<double>& x_m, double trace) {
  const double i = std::clamp(trace, 0.0, double(x_m.size() - 1));
  const std::size_t k = std::min(x_m.size() - 2, static_cast<std::size_t>(i));
  return x_m[k] + (i - double(k)) * (x_m[k + 1] - x_m[k]);
}

double dominantFrequency_hz(const Radargram& rg) {
  const std::size_t n = rg.samples();
  const double nyquist = 0.5 / rg.dt_s();
  constexpr int kBins = 256;
  std::vector<double> spectrum(kBins, 0.0);
  const std::size_t step = std::max<std::size_t>(1, rg.traces() / 16);
  for (std::size_t t = 0; t < rg.traces(); t += step) {
    const float* x = rg.trace(t);
    double mean = 0.0;
    for (std::size_t s = 0; s < n; ++s) mean += x[s];
    mean /= double(n);
    for (int k = 1; k < kBins; ++k) {
      const double w = 2.0 * units::kPi * (nyquist * k / kBins) * rg.dt_s();
      const std::complex<double> rot(std::cos(w), -std::sin(w));
      std::complex<double> phase(1.0, 0.0), sum(0.0, 0.0);
      for (std::size_t s = 0; s < n; ++s) {
        sum += (x[s] - mean) * phase;
        phase *= rot;
      }
      spectrum[k] += std::abs(sum);
    }
  }
  const int best =
      static_cast<int>(std::max_element(spectrum.begin() + 1, spectrum.end()) - spectrum.begin());
  return nyquist * best / kBins;
}

PreparedBscan prepareBscan(const Radargram& raw, const BscanPrepOptions& options,
                           const std::string& what) {
  options.validate();
  checkUsable(raw, what);
  PreparedBscan out;
  out.frequency_hz = options.frequency_hz         ? *options.frequency_hz
                     : raw.antenna().frequency_hz ? *raw.antenna().frequency_hz
                                                  : dominantFrequency_hz(raw);
  const double nyquist_hz = 0.5 / raw.dt_s();
  if (!(out.frequency_hz >= 1e6 && out.frequency_hz < nyquist_hz)) {
    throw ConfigError(fmt::format(
        "{}: a dominant frequency of {:g} MHz ({}) is impossible here: it must lie between 1 MHz "
        "and the samples' Nyquist frequency, {:g} MHz",
        what, units::hzToMhz(out.frequency_hz),
        options.frequency_hz         ? "--frequency-mhz"
        : raw.antenna().frequency_hz ? "the file's antenna frequency"
                                     : "the spectrum's peak",
        units::hzToMhz(nyquist_hz)));
  }
  if (options.offset_m) {
    out.offset_m = *options.offset_m;
  } else if (raw.antenna().separation_m) {
    out.offset_m = *raw.antenna().separation_m;
  } else if (!raw.positions().empty()) {
    out.offset_m = (raw.positions()[0].tx_m - raw.positions()[0].rx_m).norm();
  }
  if (options.trace_spacing_m) {  // given: it replaces the file's own (a miscalibrated wheel)
    out.x_m.resize(raw.traces());
    for (std::size_t t = 0; t < raw.traces(); ++t)
      out.x_m[t] = static_cast<double>(t) * *options.trace_spacing_m;
  } else if (auto own = fileAlongLineDistances_m(raw)) {
    out.x_m = std::move(*own);
  } else {
    throw ConfigError(fmt::format(
        "{}: the file has no trace positions, spacing or GNSS fixes; give --trace-spacing-m",
        what));
  }
  out.trace_spacing_m = medianSpacing(out.x_m);
  out.antenna_height_m = options.antenna_height_m;
  out.pick_lag_s = options.pick_lag_periods / out.frequency_hz;
  if (options.time_zero_ns) {
    out.time_zero_s = units::nsToS(*options.time_zero_ns);
    if (out.time_zero_s >= raw.timeWindow_s())
      throw ConfigError(
          fmt::format("{}: a time zero of {:g} ns (--time-zero-ns) lies beyond the "
                      "record, which ends at {:.3g} ns",
                      what, *options.time_zero_ns, units::sToNs(raw.timeWindow_s())));
  } else if (raw.antenna().pulse_departure_s)
    out.time_zero_s = *raw.antenna().pulse_departure_s;
  else
    out.time_zero_s = directWaveTimeZero_s(raw, out.offset_m);

  out.conditioned = raw;
  proc::removeDc(out.conditioned);
  proc::DewowOptions dewow;
  dewow.window_ns = units::sToNs(2.0 / out.frequency_hz);
  if (dewow.window_ns < units::sToNs(raw.timeWindow_s()) / 2) proc::dewow(out.conditioned, dewow);
  removeRobustMeanTrace(out.conditioned);
  const std::size_t period_samples =
      std::max<std::size_t>(1, std::lround(1.0 / (out.frequency_hz * raw.dt_s())));
  out.row_gain = rowGains(out.conditioned, 2 * period_samples + 1);
  Radargram env = out.conditioned;
  proc::envelope(env);
  out.envelope = std::move(env.data());

  // The image: time resampled to rows_per_period rows per period.
  out.row_dt_s = 1.0 / (out.frequency_hz * options.rows_per_period);
  out.rows = std::max(1, static_cast<int>(std::floor(raw.timeWindow_s() / out.row_dt_s)));
  if (options.column_spacing_m_mhz > 0 && out.trace_spacing_m > 0)
    out.column_traces =
        options.column_spacing_m_mhz / (out.frequency_hz * 1e-6) / out.trace_spacing_m;
  const double cols = std::floor(double(raw.traces() - 1) / out.column_traces) + 1;
  constexpr double kMaxImageCells = 2e8;
  if (!(cols * out.rows <= kMaxImageCells)) {
    throw ConfigError(fmt::format(
        "{}: the detector's image would have {:g} x {} cells (trace spacing {:g} m, frequency "
        "{:g} MHz): check the trace spacing and the frequency",
        what, cols, out.rows, out.trace_spacing_m, units::hzToMhz(out.frequency_hz)));
  }
  out.cols = static_cast<int>(cols);
  const std::size_t plane = static_cast<std::size_t>(out.rows) * out.cols;
  out.image.assign(2 * plane, 0.0f);
  const std::size_t n = raw.samples();
  for (int r = 0; r < out.rows; ++r) {
    const double pos = out.timeOfRow(r) / raw.dt_s();
    const std::size_t s0 = std::min<std::size_t>(n - 1, static_cast<std::size_t>(pos));
    const std::size_t s1 = std::min(n - 1, s0 + 1);
    const float w = static_cast<float>(pos - double(s0));
    const float g0 = out.row_gain[s0], g1 = out.row_gain[s1];
    const auto sampleAt = [&](std::size_t t, float& a, float& e) {
      a = (1 - w) * g0 * out.conditioned.at(s0, t) + w * g1 * out.conditioned.at(s1, t);
      e = (1 - w) * g0 * out.envelopeAt(s0, t) + w * g1 * out.envelopeAt(s1, t);
    };
    for (int c = 0; c < out.cols; ++c) {
      const double trace = out.traceOfColumn(c);
      const std::size_t t0 = std::min<std::size_t>(raw.traces() - 1, std::size_t(trace));
      const std::size_t t1 = std::min(raw.traces() - 1, t0 + 1);
      const float u = static_cast<float>(trace - double(t0));
      float a0, e0, a1, e1;
      sampleAt(t0, a0, e0);
      sampleAt(t1, a1, e1);
      const float a = (1 - u) * a0 + u * a1, e = (1 - u) * e0 + u * e1;
      const std::size_t i = static_cast<std::size_t>(r) * out.cols + static_cast<std::size_t>(c);
      out.image[i] = std::clamp(a * kImageScale, -1.0f, 1.0f);
      out.image[plane + i] = std::clamp(e * kImageScale, -1.0f, 1.0f);
    }
  }
  return out;
}

bool hasSignal(const Radargram& rg) {
  return std::any_of(rg.data().begin(), rg.data().end(), [](float v) { return v != 0.0f; });
}

PreparedBscan withoutData(PreparedBscan b, bool keep_image) {
  b.conditioned = Radargram();
  b.envelope = {};
  b.row_gain = {};
  if (!keep_image) b.image = {};
  return b;
}

}  // namespace gprmap::detect
