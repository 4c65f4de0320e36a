#pragma once
/// \file
/// Source waveforms of gprMax's `#waveform` command, with gprMax's definitions (delays and
/// normalizations), so that identical input files drive identical sources.

#include <string>
#include <string_view>

namespace gprmap::sim {

enum class WaveformType {
  kGaussian,
  kGaussianDot,
  kGaussianDotNorm,
  kGaussianDotDot,
  kGaussianDotDotNorm,
  kRicker,
  kSine,
  kContSine,
};

/// Parses gprMax's waveform name ("ricker", "gaussiandot", ...); throws ConfigError otherwise.
WaveformType parseWaveformType(std::string_view name);
std::string_view waveformTypeName(WaveformType type);

struct Waveform {
  std::string id;
  WaveformType type = WaveformType::kRicker;
  double amplitude = 1.0;
  double frequency_hz = 1e9;

  /// Value at time t_s after the source's start. Gaussian family: delayed by chi = 1/f
  /// (gaussian, gaussiandot*) or sqrt(2)/f (gaussiandotdot*, ricker), zeta = 2 pi^2 f^2 resp.
  /// pi^2 f^2; `sine` is one period; `contsine` ramps up over 4 periods.
  double value(double t_s) const;
  /// Time of the waveform's main lobe (the delay chi, or a quarter period for the sines) [s].
  double onset_s() const;
};

}  // namespace gprmap::sim
