// Processing steps against known answers on synthetic radargrams.

#include <gtest/gtest.h>

#include <cmath>

#include "gprmap/core/error.h"
#include "gprmap/core/units.h"
#include "gprmap/proc/filters.h"

namespace gprmap::proc {
namespace {

constexpr double kDt = 0.1e-9;  // 10 GS/s
constexpr float kTight = 1e-4f;

Radargram filled(std::size_t samples, std::size_t traces,
                 const std::function<double(double t_ns, std::size_t trace)>& f) {
  Radargram rg(samples, traces, kDt);
  for (std::size_t t = 0; t < traces; ++t)
    for (std::size_t s = 0; s < samples; ++s) rg.at(s, t) = static_cast<float>(f(s * kDt * 1e9, t));
  return rg;
}

double rms(const Radargram& rg, std::size_t trace, std::size_t from, std::size_t to) {
  double sum = 0.0;
  for (std::size_t s = from; s < to; ++s) sum += rg.at(s, trace) * rg.at(s, trace);
  return std::sqrt(sum / static_cast<double>(to - from));
}

TEST(Filters, TimeZeroPicksTheDirectWaveAndCutsBeforeIt) {
  // A pulse peaking at 3.0 ns on every trace.
  Radargram rg =
      filled(400, 4, [](double t, std::size_t) { return std::exp(-std::pow((t - 3.0) / 0.2, 2)); });
  TimeZeroOptions peak;
  peak.method = "peak";
  Radargram a = rg;
  EXPECT_EQ(correctTimeZero(a, peak), 30u);
  EXPECT_EQ(a.samples(), 370u);
  EXPECT_NEAR(a.timeZero_s(), 0.0, 1e-15);
  EXPECT_FLOAT_EQ(a.at(0, 2), 1.0f);  // the peak is now sample 0
  TimeZeroOptions first;
  first.threshold = 0.5;  // exp(-x^2) = 0.5 at x = 0.83 -> 2.83 ns
  Radargram b = rg;
  EXPECT_EQ(correctTimeZero(b, first), 29u);
  TimeZeroOptions offset = peak;
  offset.offset_ns =
      0.25;  // zero 2.5 samples before the peak: keeps samples from 27, t0 = -0.05 ns
  Radargram c = rg;
  correctTimeZero(c, offset);
  EXPECT_EQ(c.samples(), 373u);
  EXPECT_NEAR(c.timeZero_s(), -0.05e-9, 1e-15);
  // A stated pulse departure stays on the same sample; one the cut removes is dropped.
  Radargram d = rg;
  d.antenna().pulse_departure_s = 2.9e-9;  // sample 29
  correctTimeZero(d, peak);                // cuts 30 samples
  EXPECT_FALSE(d.antenna().pulse_departure_s.has_value());
  Radargram e = rg;
  e.antenna().pulse_departure_s = 3.5e-9;  // sample 35
  correctTimeZero(e, peak);
  ASSERT_TRUE(e.antenna().pulse_departure_s.has_value());
  EXPECT_NEAR(*e.antenna().pulse_departure_s, 0.5e-9, 1e-15);
}

TEST(Filters, DewowAndDcRemoveSlowComponents) {
  // A 1 GHz signal on a slowly decaying wow and an offset.
  Radargram rg = filled(1000, 2, [](double t, std::size_t) {
    return std::sin(2 * units::kPi * t) + 5.0 + 20.0 * std::exp(-t / 30.0);
  });
  DewowOptions o;
  o.window_ns = 2.0;  // two periods
  dewow(rg, o);
  // Away from the ends the sine is left and the wow gone.
  for (std::size_t s = 100; s < 900; s += 37) {
    EXPECT_NEAR(rg.at(s, 0), std::sin(2 * units::kPi * s * 0.1), 0.05) << s;
  }
  Radargram dc = filled(100, 3, [](double t, std::size_t tr) { return 7.0 + tr + std::cos(t); });
  removeDc(dc);
  // Each trace's constant goes, the cosine stays: what is left is cos(t) less its own mean.
  double mean_cos = 0.0;
  for (std::size_t s = 0; s < 100; ++s) mean_cos += std::cos(s * kDt * 1e9) / 100.0;
  for (std::size_t t = 0; t < 3; ++t) {
    double mean = 0.0;
    for (std::size_t s = 0; s < 100; ++s) {
      mean += dc.at(s, t);
      EXPECT_NEAR(dc.at(s, t), std::cos(s * kDt * 1e9) - mean_cos, 1e-5) << s << " " << t;
    }
    EXPECT_NEAR(mean / 100.0, 0.0, 1e-5);
  }
}

TEST(Filters, BackgroundRemovalKeepsPointReflectorsAndDropsFlatLayers) {
  // A flat layer on every trace at 2 ns, a point reflector on trace 10 only at 5 ns.
  auto make = [] {
    return filled(100, 21, [](double t, std::size_t tr) {
      return std::exp(-std::pow((t - 2.0) / 0.3, 2)) +
             (tr == 10 ? std::exp(-std::pow((t - 5.0) / 0.3, 2)) : 0.0);
    });
  };
  Radargram rg = make();
  removeBackground(rg);
  EXPECT_NEAR(rg.at(20, 3), 0.0f, kTight);               // layer gone
  EXPECT_NEAR(rg.at(50, 10), 1.0f - 1.0f / 21, kTight);  // point kept (minus its share of the mean)
  Radargram moving = make();
  BackgroundOptions window;
  window.window_traces = 5;
  removeBackground(moving, window);
  EXPECT_NEAR(moving.at(20, 0), 0.0f, kTight);
  EXPECT_NEAR(moving.at(50, 10), 1.0f - 1.0f / 5, kTight);  // window of 5 around trace 10
  EXPECT_NEAR(moving.at(50, 3), 0.0f, kTight);              // outside the point's windows
}

TEST(Filters, GainsFollowTheirFormulas) {
  Radargram rg = filled(200, 1, [](double, std::size_t) { return 1.0; });
  TpowOptions tp;
  tp.power = 2.0;
  Radargram a = rg;
  tpowGain(a, tp);
  EXPECT_NEAR(a.at(50, 0), 25.0f, kTight);  // t = 5 ns
  EXPECT_EQ(a.at(0, 0), 0.0f);
  SecOptions sec;
  sec.power = 1.0;
  sec.alpha_per_ns = 0.1;
  Radargram b = rg;
  secGain(b, sec);
  EXPECT_NEAR(b.at(100, 0), 10.0 * std::exp(1.0), 1e-3);
  sec.max_gain = 3.0;
  Radargram c = rg;
  secGain(c, sec);
  EXPECT_FLOAT_EQ(c.at(100, 0), 3.0f);
  // AGC levels a decaying sine to unit RMS.
  Radargram d = filled(2000, 1, [](double t, std::size_t) {
    return 100.0 * std::exp(-t / 40.0) * std::sin(2 * units::kPi * t);
  });
  AgcOptions ao;
  ao.window_ns = 10.0;
  agc(d, ao);
  EXPECT_NEAR(rms(d, 0, 200, 400), 1.0, 0.05);
  EXPECT_NEAR(rms(d, 0, 1500, 1700), 1.0, 0.05);
}

TEST(Filters, BandpassPassesTheBandAndStopsTheRest) {
  // 200 MHz and 2 GHz sines; keep 100-400 MHz.
  Radargram rg = filled(4000, 1, [](double t, std::size_t) {
    return std::sin(2 * units::kPi * 0.2 * t) + std::sin(2 * units::kPi * 2.0 * t);
  });
  BandpassOptions o;
  o.low_mhz = 100;
  o.high_mhz = 400;
  bandpass(rg, o);
  for (std::size_t s = 1000; s < 3000; s += 101) {
    EXPECT_NEAR(rg.at(s, 0), std::sin(2 * units::kPi * 0.2 * s * 0.1), 0.02) << s;
  }
  BandpassOptions bad;
  bad.low_mhz = 500;
  bad.high_mhz = 100;
  EXPECT_THROW(bandpass(rg, bad), ConfigError);
}

TEST(Filters, EnvelopeOfAModulatedCarrier) {
  Radargram rg = filled(4000, 1, [](double t, std::size_t) {
    return std::exp(-std::pow((t - 200.0) / 60.0, 2)) * std::cos(2 * units::kPi * 1.0 * t);
  });
  envelope(rg);
  for (std::size_t s = 1000; s < 3000; s += 97) {
    EXPECT_NEAR(rg.at(s, 0), std::exp(-std::pow((s * 0.1 - 200.0) / 60.0, 2)), 0.01) << s;
  }
}

TEST(Filters, InterpolationToAFixedSpacing) {
  // Traces 0.1 m apart whose samples equal their distance: resampled at 0.04 m they stay exact.
  Radargram rg = filled(5, 6, [](double, std::size_t tr) { return 0.1 * tr; });
  rg.traceSpacing_m() = 0.1;
  InterpolationOptions o;
  o.spacing_m = 0.04;
  interpolateTraces(rg, o);
  ASSERT_EQ(rg.traces(), 13u);  // 0 .. 0.48 m
  for (std::size_t t = 0; t < rg.traces(); ++t) EXPECT_NEAR(rg.at(2, t), 0.04 * t, 1e-6);
  EXPECT_DOUBLE_EQ(*rg.traceSpacing_m(), 0.04);
  Radargram none(5, 3, kDt);
  EXPECT_THROW(interpolateTraces(none, o), ConfigError);
}

}  // namespace
}  // namespace gprmap::proc
