#include "gprmap/detect/classical_detector.h"

#include <algorithm>
#include <cmath>

#include "gprmap/core/options.h"
#include "gprmap/core/units.h"
#include "gprmap/detect/hyperbola_fit.h"

namespace gprmap::detect {
namespace {

struct Peak {
  std::size_t trace = 0;
  double sample = 0.0;
  float value = 0.0f;
  int next = -1;  ///< index of the linked peak in the next trace
  bool has_previous = false;
};

/// Local maxima of the gained envelope per trace, each the largest within half a period
/// (`separation` samples) either way, so that envelope ripple gives one peak per reflection.
std::vector<std::vector<Peak>> peaksPerTrace(const PreparedBscan& b, double threshold,
                                             double min_relative, double separation) {
  const std::size_t n = b.conditioned.samples();
  const float floor =
      static_cast<float>(min_relative) * *std::max_element(b.envelope.begin(), b.envelope.end());
  std::vector<std::vector<Peak>> peaks(b.conditioned.traces());
  for (std::size_t t = 0; t < peaks.size(); ++t) {
    for (std::size_t s = 1; s + 1 < n; ++s) {
      const float v = b.envelopeAt(s, t) * b.row_gain[s];
      if (v < threshold || b.envelopeAt(s, t) < floor) continue;
      if (v >= b.envelopeAt(s - 1, t) * b.row_gain[s - 1] &&
          v > b.envelopeAt(s + 1, t) * b.row_gain[s + 1])
        peaks[t].push_back({t, double(s), v});
    }
    std::vector<Peak> kept;
    for (const Peak& p : peaks[t]) {
      const bool dominated = std::any_of(peaks[t].begin(), peaks[t].end(), [&](const Peak& q) {
        return std::abs(q.sample - p.sample) < separation &&
               (q.value > p.value || (q.value == p.value && q.sample < p.sample));
      });
      if (!dominated) kept.push_back(p);
    }
    peaks[t] = std::move(kept);
  }
  return peaks;
}

/// Splits a chain (one point per trace, in trace order) at the latest point between any two
/// apexes that are more than `depth` samples deep and `min_separation` traces apart.
std::vector<std::vector<Peak>> splitAtApexes(const std::vector<Peak>& chain, double depth,
                                             std::size_t min_separation) {
  std::vector<std::size_t> minima;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    // A local minimum of time whose rise on both sides reaches `depth` before any earlier point.
    const double t = chain[i].sample;
    bool left = i == 0, right = i + 1 == chain.size();
    for (std::size_t j = i; j-- > 0;) {
      if (chain[j].sample < t) break;
      if (chain[j].sample >= t + depth) {
        left = true;
        break;
      }
    }
    for (std::size_t j = i + 1; j < chain.size(); ++j) {
      if (chain[j].sample < t) break;
      if (chain[j].sample >= t + depth) {
        right = true;
        break;
      }
    }
    if (left && right &&
        (minima.empty() || chain[minima.back()].sample != t || i > minima.back() + 1))
      minima.push_back(i);
  }
  // Apexes closer than `min_separation` traces are one apex with jittery picks: keep the earlier.
  std::vector<std::size_t> kept;
  for (std::size_t m : minima) {
    if (!kept.empty() && m - kept.back() < min_separation) {
      if (chain[m].sample < chain[kept.back()].sample) kept.back() = m;
      continue;
    }
    kept.push_back(m);
  }
  minima = kept;
  std::vector<std::vector<Peak>> parts;
  std::size_t start = 0;
  for (std::size_t k = 0; k + 1 < minima.size(); ++k) {
    std::size_t cut = minima[k];
    for (std::size_t j = minima[k]; j <= minima[k + 1]; ++j)
      if (chain[j].sample > chain[cut].sample) cut = j;
    parts.emplace_back(chain.begin() + static_cast<std::ptrdiff_t>(start),
                       chain.begin() + static_cast<std::ptrdiff_t>(cut + 1));
    start = cut;
  }
  parts.emplace_back(chain.begin() + static_cast<std::ptrdiff_t>(start), chain.end());
  return parts;
}

}  // namespace

void ClassicalOptions::validate() const {
  options::requirePositive("classical", "threshold", threshold);
  options::requirePositive("classical", "link_periods", link_periods);
  options::requireInRange("classical", "min_relative", min_relative, 0.0, 1.0);
  options::requireInRange("classical", "min_traces", min_traces, 4, 100000);
  options::requirePositive("classical", "max_rms_periods", max_rms_periods);
}

std::vector<Candidate> detectClassical(const PreparedBscan& b, const ClassicalOptions& options) {
  options.validate();
  const double dt = b.conditioned.dt_s();
  const double period_samples = 1.0 / (b.frequency_hz * dt);
  std::vector<std::vector<Peak>> peaks =
      peaksPerTrace(b, options.threshold, options.min_relative, 0.5 * period_samples);
  // Column connection: every peak links to the nearest free peak of the next trace.
  const double link = options.link_periods * period_samples;
  for (std::size_t t = 0; t + 1 < peaks.size(); ++t) {
    for (Peak& p : peaks[t]) {
      int best = -1;
      double best_gap = link;
      for (std::size_t k = 0; k < peaks[t + 1].size(); ++k) {
        const double gap = std::abs(peaks[t + 1][k].sample - p.sample);
        if (!peaks[t + 1][k].has_previous && gap <= best_gap) {
          best = static_cast<int>(k);
          best_gap = gap;
        }
      }
      if (best >= 0) {
        p.next = best;
        peaks[t + 1][static_cast<std::size_t>(best)].has_previous = true;
      }
    }
  }
  std::vector<Candidate> candidates;
  HyperbolaFitOptions fit_options;
  fit_options.offset_m = b.offset_m;
  fit_options.time_zero_s = b.pickedTimeZero_s();
  for (std::size_t t = 0; t < peaks.size(); ++t) {
    for (const Peak& head : peaks[t]) {
      if (head.has_previous) continue;
      std::vector<Peak> chain = {head};
      while (chain.back().next >= 0)
        chain.push_back(peaks[chain.back().trace + 1][static_cast<std::size_t>(chain.back().next)]);
      for (const std::vector<Peak>& part : splitAtApexes(
               chain, 0.5 * period_samples, static_cast<std::size_t>(options.min_traces))) {
        if (static_cast<int>(part.size()) < options.min_traces) continue;
        std::vector<HyperbolaPoint> points;
        for (const Peak& p : part) points.push_back({b.x_m[p.trace], p.sample * dt});
        const HyperbolaFit fit = fitHyperbola(points, fit_options);
        if (!fit.converged || fit.velocity_m_per_ns <= 0.01 || fit.velocity_m_per_ns >= 0.3 ||
            fit.rms_residual_s > options.max_rms_periods * period_samples * dt)
          continue;
        const auto apex =
            std::min_element(part.begin(), part.end(),
                             [](const Peak& a, const Peak& c) { return a.sample < c.sample; });
        // A hyperbola rises on both sides of its apex (a dipping layer only on one), unless the
        // line cuts one flank off.
        const double rise = 0.2 * period_samples;
        const bool left_open = part.front().trace == 0;
        const bool right_open = part.back().trace + 1 == b.conditioned.traces();
        if ((!left_open && part.front().sample < apex->sample + rise) ||
            (!right_open && part.back().sample < apex->sample + rise))
          continue;
        Candidate c;
        double mean = 0.0, latest = 0.0;
        for (const Peak& p : part) {
          mean += p.value / double(part.size());
          latest = std::max(latest, p.sample);
        }
        const auto point = [&](const Peak& p) {
          return ImagePoint{double(p.trace), units::sToNs(p.sample * dt)};
        };
        c.keypoints = {point(part.front()), point(*apex), point(part.back())};
        c.box = {double(part.front().trace), double(part.back().trace),
                 units::sToNs(apex->sample * dt), units::sToNs(latest * dt)};
        c.score = 1.0 - std::exp(-mean / (2.0 * options.threshold));
        candidates.push_back(c);
      }
    }
  }
  return suppressOverlaps(std::move(candidates), 0.5);
}

}  // namespace gprmap::detect
