#include "gprmap/sim/waveform.h"

#include <fmt/format.h>

#include <cmath>

#include "gprmap/core/error.h"
#include "gprmap/core/units.h"

namespace gprmap::sim {
namespace {

struct NamedType {
  std::string_view name;
  WaveformType type;
};
constexpr NamedType kTypes[] = {
    {"gaussian", WaveformType::kGaussian},
    {"gaussiandot", WaveformType::kGaussianDot},
    {"gaussiandotnorm", WaveformType::kGaussianDotNorm},
    {"gaussiandotdot", WaveformType::kGaussianDotDot},
    {"gaussiandotdotnorm", WaveformType::kGaussianDotDotNorm},
    {"ricker", WaveformType::kRicker},
    {"sine", WaveformType::kSine},
    {"contsine", WaveformType::kContSine},
};

bool isSecondDerivativeFamily(WaveformType t) {
  return t == WaveformType::kGaussianDotDot || t == WaveformType::kGaussianDotDotNorm ||
         t == WaveformType::kRicker;
}

}  // namespace

WaveformType parseWaveformType(std::string_view name) {
  for (const auto& t : kTypes) {
    if (t.name == name) return t.type;
  }
  throw ConfigError(
      fmt::format("unknown waveform type '{}' (expected gaussian, gaussiandot, gaussiandotnorm, "
                  "gaussiandotdot, gaussiandotdotnorm, ricker, sine or contsine)",
                  name));
}

std::string_view waveformTypeName(WaveformType type) {
  for (const auto& t : kTypes) {
    if (t.type == type) return t.name;
  }
  return "unknown";
}

double Waveform::onset_s() const {
  if (type == WaveformType::kSine || type == WaveformType::kContSine) {
    return 0.25 / frequency_hz;
  }
  return isSecondDerivativeFamily(type) ? std::sqrt(2.0) / frequency_hz : 1.0 / frequency_hz;
}

double Waveform::value(double t) const {
  const double f = frequency_hz;
  const double pi2 = units::kPi * units::kPi;
  const double chi = onset_s();
  const double zeta = isSecondDerivativeFamily(type) ? pi2 * f * f : 2.0 * pi2 * f * f;
  const double delay = t - chi;
  const double g = std::exp(-zeta * delay * delay);
  double v = 0.0;
  switch (type) {
    case WaveformType::kGaussian:
      v = g;
      break;
    case WaveformType::kGaussianDot:
      v = -2.0 * zeta * delay * g;
      break;
    case WaveformType::kGaussianDotNorm:
      v = -2.0 * zeta * delay * g * std::sqrt(std::exp(1.0) / (2.0 * zeta));
      break;
    case WaveformType::kGaussianDotDot:
      v = 2.0 * zeta * (2.0 * zeta * delay * delay - 1.0) * g;
      break;
    case WaveformType::kGaussianDotDotNorm:
      v = (2.0 * zeta * delay * delay - 1.0) * g;
      break;
    case WaveformType::kRicker:
      v = -(2.0 * zeta * delay * delay - 1.0) * g;
      break;
    case WaveformType::kSine:
      v = (t * f > 1.0) ? 0.0 : std::sin(2.0 * units::kPi * f * t);
      break;
    case WaveformType::kContSine: {
      const double ramp = std::min(1.0, 0.25 * t * f);
      v = ramp * std::sin(2.0 * units::kPi * f * t);
      break;
    }
  }
  return amplitude * v;
}

}  // namespace gprmap::sim
