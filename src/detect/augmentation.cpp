#include "gprmap/detect/augmentation.h"

#include <cmath>

#include "gprmap/core/units.h"

namespace gprmap::detect {
namespace {

/// Ricker wavelet of centre frequency f at time tau from its peak.
double ricker(double f, double tau) {
  const double a = units::kPi * f * tau;
  return (1.0 - 2.0 * a * a) * std::exp(-a * a);
}

/// RMS of the data after removing the mean trace.
double backgroundFreeRms(const Radargram& rg) {
  std::vector<double> mean(rg.samples(), 0.0);
  for (std::size_t t = 0; t < rg.traces(); ++t)
    for (std::size_t s = 0; s < rg.samples(); ++s) mean[s] += rg.at(s, t);
  double sum = 0.0;
  for (std::size_t t = 0; t < rg.traces(); ++t)
    for (std::size_t s = 0; s < rg.samples(); ++s) {
      const double v = rg.at(s, t) - mean[s] / double(rg.traces());
      sum += v * v;
    }
  return std::sqrt(sum / double(rg.data().size()));
}

void shiftLabels(LabelledLine& line, double dt_ns) {
  for (HyperbolaLabel& h : line.hyperbolas) {
    for (ImagePoint* p : {&h.left, &h.apex, &h.right}) p->time_ns += dt_ns;
    for (ImagePoint& p : h.curve) p.time_ns += dt_ns;
    h.box.time_min_ns += dt_ns;
    h.box.time_max_ns += dt_ns;
  }
  line.time_zero_ns += dt_ns;
}

void decimate(LabelledLine& line, std::size_t start) {
  const Radargram& in = line.radargram;
  const std::size_t traces = (in.traces() - start + 1) / 2;
  Radargram resized(in.samples(), traces, in.dt_s());
  for (std::size_t t = 0; t < traces; ++t)
    std::copy(in.trace(start + 2 * t), in.trace(start + 2 * t) + in.samples(), resized.trace(t));
  resized.antenna() = in.antenna();
  resized.setTimeZero(in.timeZero_s());
  if (in.traceSpacing_m()) resized.traceSpacing_m() = 2.0 * *in.traceSpacing_m();
  for (std::size_t t = 0; t < traces && !in.positions().empty(); ++t)
    resized.positions().push_back(in.positions()[start + 2 * t]);
  line.radargram = std::move(resized);
  const auto map = [&](double trace) { return (trace - double(start)) / 2.0; };
  for (HyperbolaLabel& h : line.hyperbolas) {
    for (ImagePoint* p : {&h.left, &h.apex, &h.right}) p->trace = map(p->trace);
    for (ImagePoint& p : h.curve) p.trace = map(p.trace);
    h.box.trace_min = map(h.box.trace_min);
    h.box.trace_max = map(h.box.trace_max);
  }
}

}  // namespace

LabelledLine augmentLine(const LabelledLine& line, double frequency_hz,
                         const AugmentationOptions& o, Rng& rng) {
  LabelledLine out = line;
  Radargram& rg = out.radargram;
  const double dt = rg.dt_s();
  const double rms = std::max(backgroundFreeRms(rg), 1e-30);
  if (rng.uniform() < o.decimate_probability && rg.traces() >= 32)
    decimate(out, static_cast<std::size_t>(rng.integer(0, 1)));
  const int shift = static_cast<int>(
      std::lround(rng.uniform(-o.max_shift_periods, o.max_shift_periods) / (frequency_hz * dt)));
  if (shift != 0) {
    const long n = static_cast<long>(rg.samples());
    for (std::size_t t = 0; t < rg.traces(); ++t) {
      std::vector<float> copy(rg.trace(t), rg.trace(t) + n);
      for (long s = 0; s < n; ++s) {
        const long from = std::clamp(s - shift, 0l, n - 1);
        rg.trace(t)[s] = copy[static_cast<std::size_t>(from)];
      }
    }
    shiftLabels(out, units::sToNs(shift * dt));
  }
  if (rng.uniform() < o.clutter_probability) {
    const int events = rng.integer(1, o.max_clutter_events);
    for (int e = 0; e < events; ++e) {
      const double t0 = rng.uniform(0.1, 0.9) * rg.timeWindow_s();
      const double slope = rng.uniform(-1.0, 1.0) * rg.timeWindow_s() / double(rg.traces());
      const double amplitude = rng.uniform(0.5, 3.0) * rms * (rng.uniform() < 0.5 ? -1 : 1);
      const std::size_t first = static_cast<std::size_t>(rng.integer(0, int(rg.traces()) / 2));
      const std::size_t last =
          std::min(rg.traces(), first + rg.traces() / 2 +
                                    static_cast<std::size_t>(rng.integer(0, int(rg.traces()) / 2)));
      for (std::size_t t = first; t < last; ++t) {
        const double tc = t0 + slope * double(t - first);
        for (std::size_t s = 0; s < rg.samples(); ++s) {
          const double tau = double(s) * dt - tc;
          if (std::abs(tau) * frequency_hz < 1.5)
            rg.at(s, t) += static_cast<float>(amplitude * ricker(frequency_hz, tau));
        }
      }
    }
  }
  if (rng.uniform() < o.gain_probability) {
    const double p = rng.uniform(-o.max_gain_power, o.max_gain_power);
    const double window = rg.timeWindow_s();
    for (std::size_t s = 0; s < rg.samples(); ++s) {
      const float g = static_cast<float>(std::pow(std::max(double(s) * dt, dt) / window, p));
      for (std::size_t t = 0; t < rg.traces(); ++t) rg.at(s, t) *= g;
    }
  }
  if (rng.uniform() < o.noise_probability) {
    const double sigma = rng.uniform(0.0, o.max_noise) * rms;
    for (float& v : rg.data()) v += static_cast<float>(sigma * rng.normal());
  }
  return out;
}

}  // namespace gprmap::detect
