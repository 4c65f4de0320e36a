// Frequency-domain steps: zero-phase band-pass and the Hilbert envelope.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fft.h"
#include "gprmap/core/error.h"
#include "gprmap/core/options.h"
#include "gprmap/core/units.h"
#include "gprmap/proc/filters.h"

namespace gprmap::proc {
namespace {

/// Every trace, zero-padded to `gain.size()`, through the FFT, times a real gain per frequency
/// bin, and back: the real part (or the magnitude, for the analytic signal) replaces the trace.
void applySpectralGain(Radargram& rg, const std::vector<float>& gain, bool magnitude) {
  const int n = static_cast<int>(rg.samples());
  const int nfft = static_cast<int>(gain.size());
  detail::Fft1d forward(nfft, FFTW_FORWARD), backward(nfft, FFTW_BACKWARD);
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    float* tr = rg.trace(t);
    std::complex<float>* a = forward.data();
    for (int s = 0; s < nfft; ++s) a[s] = s < n ? tr[s] : 0.0f;
    forward.execute();
    std::complex<float>* b = backward.data();
    for (int k = 0; k < nfft; ++k) b[k] = a[k] * gain[static_cast<std::size_t>(k)];
    backward.execute();
    for (int s = 0; s < n; ++s) tr[s] = magnitude ? std::abs(b[s]) : b[s].real();
  }
}

}  // namespace

void BandpassOptions::validate() const {
  options::requireNonNegative("bandpass", "low_mhz", low_mhz);
  options::requirePositive("bandpass", "high_mhz", high_mhz);
  if (!(high_mhz > low_mhz)) {
    throw ConfigError(
        fmt::format("bandpass.high_mhz ({}) must be above low_mhz ({})", high_mhz, low_mhz));
  }
  options::requireInRange("bandpass", "taper", taper, 0.0, 1.0);
}

void bandpass(Radargram& rg, const BandpassOptions& o) {
  o.validate();
  const double nyquist_mhz = 0.5 / rg.dt_s() * 1e-6;
  if (o.low_mhz >= nyquist_mhz) {
    throw ConfigError(fmt::format(
        "bandpass.low_mhz ({} MHz) is at or above the data's Nyquist frequency ({:.6g} MHz): the "
        "filter would leave nothing",
        o.low_mhz, nyquist_mhz));
  }
  const int n = static_cast<int>(rg.samples());
  const int nfft = detail::fastFftSize(2 * n);  // padded: no wrap-around of the filter's tails
  const double df_mhz = 1.0 / (nfft * rg.dt_s()) * 1e-6;
  const double width = o.taper * (o.high_mhz - o.low_mhz);
  std::vector<float> window(static_cast<std::size_t>(nfft));
  for (int k = 0; k < nfft; ++k) {
    const double f = std::abs(detail::signedBin(k, nfft)) * df_mhz;
    double w = 0.0;
    if (f >= o.low_mhz && f <= o.high_mhz) {
      w = 1.0;
    } else if (width > 0.0 && f < o.low_mhz && f > o.low_mhz - width) {
      w = 0.5 * (1.0 + std::cos(units::kPi * (o.low_mhz - f) / width));
    } else if (width > 0.0 && f > o.high_mhz && f < o.high_mhz + width) {
      w = 0.5 * (1.0 + std::cos(units::kPi * (f - o.high_mhz) / width));
    }
    window[static_cast<std::size_t>(k)] = static_cast<float>(w / nfft);
  }
  applySpectralGain(rg, window, false);
}

void envelope(Radargram& rg) {
  const int n = static_cast<int>(rg.samples());
  const int nfft = detail::fastFftSize(2 * n);
  // Analytic signal: keep DC and Nyquist, double positive frequencies, drop negative ones.
  std::vector<float> gain(static_cast<std::size_t>(nfft));
  for (int k = 0; k < nfft; ++k) {
    const int sk = detail::signedBin(k, nfft);
    gain[static_cast<std::size_t>(k)] =
        ((k == 0 || 2 * k == nfft) ? 1.0f : (sk > 0 ? 2.0f : 0.0f)) / static_cast<float>(nfft);
  }
  applySpectralGain(rg, gain, true);
}

}  // namespace gprmap::proc
