#pragma once
// Comparison of two B-scans (samples x traces, row-major (iteration, trace) as gprMax stores
// them): per-trace maximum difference relative to the reference peak, and per-trace correlation.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace gprmap::test {

struct BscanAgreement {
  double max_rel_diff = 0.0;        ///< max over traces of max|sim - ref| / peak|ref|
  double max_rel_diff_bg = 0.0;     ///< the same after removing each B-scan's mean trace,
                                    ///< relative to the peak of the background-removed reference
  double min_correlation = 1.0;     ///< min over traces of Pearson correlation
  double min_correlation_bg = 1.0;  ///< the same after mean-trace removal (B-scans only)
};

inline std::vector<double> removeMeanTrace(const std::vector<float>& v, std::size_t samples,
                                           std::size_t traces) {
  std::vector<double> out(v.begin(), v.end());
  for (std::size_t s = 0; s < samples; ++s) {
    double mean = 0.0;
    for (std::size_t t = 0; t < traces; ++t) mean += v[s * traces + t];
    mean /= static_cast<double>(traces);
    for (std::size_t t = 0; t < traces; ++t) out[s * traces + t] -= mean;
  }
  return out;
}

inline double peakAbs(const std::vector<double>& v) {
  double p = 0.0;
  for (double x : v) p = std::max(p, std::fabs(x));
  return p;
}

/// Worst per-trace relative difference and correlation between `sim` and `ref`.
inline void compareTraces(const std::vector<double>& sim, const std::vector<double>& ref,
                          std::size_t samples, std::size_t traces, double& max_rel_diff,
                          double& min_corr) {
  const double peak = peakAbs(ref);
  max_rel_diff = 0.0;
  min_corr = 1.0;
  for (std::size_t t = 0; t < traces; ++t) {
    double diff = 0.0, ms = 0.0, mr = 0.0;
    for (std::size_t s = 0; s < samples; ++s) {
      diff = std::max(diff, std::fabs(sim[s * traces + t] - ref[s * traces + t]));
      ms += sim[s * traces + t];
      mr += ref[s * traces + t];
    }
    ms /= samples;
    mr /= samples;
    double sxy = 0.0, sxx = 0.0, syy = 0.0;
    for (std::size_t s = 0; s < samples; ++s) {
      const double a = sim[s * traces + t] - ms, b = ref[s * traces + t] - mr;
      sxy += a * b;
      sxx += a * a;
      syy += b * b;
    }
    const double corr = (sxx > 0 && syy > 0) ? sxy / std::sqrt(sxx * syy) : 0.0;
    max_rel_diff = std::max(max_rel_diff, diff / peak);
    min_corr = std::min(min_corr, corr);
  }
}

inline BscanAgreement agreement(const std::vector<float>& sim, const std::vector<float>& ref,
                                std::size_t samples, std::size_t traces) {
  BscanAgreement a;
  compareTraces(std::vector<double>(sim.begin(), sim.end()),
                std::vector<double>(ref.begin(), ref.end()), samples, traces, a.max_rel_diff,
                a.min_correlation);
  if (traces > 1) {
    compareTraces(removeMeanTrace(sim, samples, traces), removeMeanTrace(ref, samples, traces),
                  samples, traces, a.max_rel_diff_bg, a.min_correlation_bg);
  }
  return a;
}

}  // namespace gprmap::test
