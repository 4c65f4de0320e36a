// gprMax's waveform definitions: delays, peaks and normalizations.

#include <gtest/gtest.h>

#include <cmath>

#include "gprmap/core/error.h"
#include "gprmap/sim/waveform.h"

namespace gprmap::sim {
namespace {

constexpr double kF = 1e9;
constexpr double kTight = 1e-12;

Waveform make(WaveformType t, double amp = 1.0) { return {"w", t, amp, kF}; }

TEST(Waveform, RickerPeaksAtItsDelayWithTheAmplitude) {
  const Waveform w = make(WaveformType::kRicker, 2.5);
  EXPECT_NEAR(w.onset_s(), std::sqrt(2.0) / kF, kTight);
  EXPECT_NEAR(w.value(std::sqrt(2.0) / kF), 2.5, kTight);
  EXPECT_LT(w.value(std::sqrt(2.0) / kF + 0.5 / kF), 0.0);  // negative side lobes
  EXPECT_NEAR(w.value(0.0), 0.0, 1e-6);                     // starts (almost) at rest
}

TEST(Waveform, GaussianFamily) {
  EXPECT_NEAR(make(WaveformType::kGaussian).value(1.0 / kF), 1.0, kTight);
  // gaussiandot is zero at its delay; its normalized variant has a unit extremum at
  // delay +- 1/sqrt(2 zeta), zeta = 2 pi^2 f^2.
  EXPECT_NEAR(make(WaveformType::kGaussianDot).value(1.0 / kF), 0.0, kTight);
  const double zeta = 2.0 * M_PI * M_PI * kF * kF;
  const double t_ext = 1.0 / kF - 1.0 / std::sqrt(2.0 * zeta);
  EXPECT_NEAR(make(WaveformType::kGaussianDotNorm).value(t_ext), 1.0, 1e-9);
  // gaussiandotdot: 2 zeta (2 zeta d^2 - 1) e^(-zeta d^2), zeta = pi^2 f^2, -2 zeta at the delay.
  const double zeta2 = M_PI * M_PI * kF * kF;
  EXPECT_NEAR(make(WaveformType::kGaussianDotDot).value(std::sqrt(2.0) / kF) / (-2.0 * zeta2), 1.0,
              1e-12);
  EXPECT_NEAR(make(WaveformType::kGaussianDotDotNorm).value(std::sqrt(2.0) / kF), -1.0, kTight);
}

TEST(Waveform, Sines) {
  const Waveform sine = make(WaveformType::kSine);
  EXPECT_NEAR(sine.value(0.25 / kF), 1.0, 1e-9);
  EXPECT_EQ(sine.value(1.01 / kF), 0.0);  // a single period
  const Waveform cont = make(WaveformType::kContSine);
  EXPECT_NEAR(cont.value(0.25 / kF), 0.0625, 1e-9);  // ramp 0.25 f t
  EXPECT_NEAR(cont.value(10.25 / kF), 1.0, 1e-9);    // full amplitude after 4 periods
}

TEST(Waveform, NamesRoundTrip) {
  for (auto t :
       {WaveformType::kGaussian, WaveformType::kGaussianDot, WaveformType::kGaussianDotNorm,
        WaveformType::kGaussianDotDot, WaveformType::kGaussianDotDotNorm, WaveformType::kRicker,
        WaveformType::kSine, WaveformType::kContSine}) {
    EXPECT_EQ(parseWaveformType(waveformTypeName(t)), t);
  }
  EXPECT_THROW(parseWaveformType("impulse"), ConfigError);
}

}  // namespace
}  // namespace gprmap::sim
