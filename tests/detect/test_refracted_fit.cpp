// The hyperbola models with antennas above the ground: the refracted ray and the straight one.

#include <gtest/gtest.h>

#include <cmath>

#include "gprmap/core/units.h"
#include "gprmap/detect/hyperbola_fit.h"

namespace gprmap::detect {
namespace {

/// A line of 50 traces 2 cm apart from x 0.7 m, offset 5 cm, time zero 1 ns, antennas 2 cm up.
HyperbolaFitOptions lineAboveTheGround(HyperbolaFitOptions::AirGap air_gap) {
  HyperbolaFitOptions o;
  o.offset_m = 0.05;
  o.time_zero_s = 1.0e-9;
  o.antenna_height_m = 0.02;
  o.air_gap = air_gap;
  return o;
}

/// The exact times of `truth` at that line's traces.
std::vector<HyperbolaPoint> exactPicks(const HyperbolaFit& truth, const HyperbolaFitOptions& o) {
  std::vector<HyperbolaPoint> pts;
  for (int i = 0; i < 50; ++i) {
    const double x = 0.7 + 0.02 * i;
    pts.push_back({x, truth.timeAt(x, o)});
  }
  return pts;
}

TEST(RefractedFit, VerticalRayAddsTheAirGapAtTheSpeedOfLight) {
  HyperbolaFitOptions o;
  o.antenna_height_m = 0.05;
  const HyperbolaFit f{0.0, 0.3, 0.1, 0.0};
  EXPECT_NEAR(f.timeAt(0.0, o), 2 * 0.05 / units::kSpeedOfLight_m_per_s + 2 * 0.3 / 0.1e9, 1e-15);
  // Far from the apex the refracted ray is faster than the straight one through the soil.
  HyperbolaFitOptions ground;
  const HyperbolaFit lower{0.0, 0.35, 0.1, 0.0};
  EXPECT_LT(f.timeAt(1.0, o), lower.timeAt(1.0, ground));
}

/// One leg's first arrival by Fermat's principle, found here by golden-section search over the
/// point u where the ray crosses the ground: min over u of hypot(u, height) / c + hypot(d - u,
/// depth) / v, for an antenna d away horizontally from the reflector.
double fermatLeg_s(double d, double height, double depth, double v_m_per_s) {
  const auto time = [&](double u) {
    return std::hypot(u, height) / units::kSpeedOfLight_m_per_s +
           std::hypot(d - u, depth) / v_m_per_s;
  };
  double lo = 0.0, hi = d;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 200; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (time(a) < time(b))
      hi = b;
    else
      lo = a;
  }
  return time(0.5 * (lo + hi));
}

// The refracted model off the apex, with the offset and time zero, against that search: each
// antenna's leg (Tx at x - s/2, Rx at x + s/2) refracted at the ground, plus t0.
TEST(RefractedFit, FlankTimesAreFermatsFirstArrivalsOfBothLegs) {
  const HyperbolaFitOptions o = lineAboveTheGround(HyperbolaFitOptions::AirGap::kRefracted);
  const HyperbolaFit f{1.2, 0.4, 0.08, 0.0};
  for (const double x : {1.2, 1.25, 1.4, 1.9, 0.7}) {
    const double expected = fermatLeg_s(std::abs(x - 0.025 - 1.2), 0.02, 0.4, 0.08e9) +
                            fermatLeg_s(std::abs(x + 0.025 - 1.2), 0.02, 0.4, 0.08e9) + 1.0e-9;
    EXPECT_NEAR(f.timeAt(x, o), expected, 1e-15) << x;
  }
}

TEST(RefractedFit, RecoversDepthAndVelocityWithTheAntennasAboveTheGround) {
  const HyperbolaFitOptions o = lineAboveTheGround(HyperbolaFitOptions::AirGap::kRefracted);
  const HyperbolaFit fit = fitHyperbola(exactPicks({1.2, 0.4, 0.08, 0.0}, o), o);
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.x0_m, 1.2, 1e-4);
  EXPECT_NEAR(fit.depth_m, 0.4, 1e-3);
  EXPECT_NEAR(fit.velocity_m_per_ns, 0.08, 1e-4);
}

TEST(StraightAirGap, AgreesAtTheApexAndIsSlowerOnTheFlanks) {
  HyperbolaFitOptions refracted, straight;
  refracted.antenna_height_m = straight.antenna_height_m = 0.05;
  straight.air_gap = HyperbolaFitOptions::AirGap::kStraight;
  const HyperbolaFit f{0.0, 0.3, 0.1, 0.0};
  EXPECT_NEAR(f.timeAt(0.0, straight), f.timeAt(0.0, refracted), 1e-15);
  // The straight leg: sqrt(x^2 + (h + z)^2) split at the ground in the ratio h : z.
  const double leg = std::hypot(0.5, 0.35);
  EXPECT_NEAR(f.timeAt(0.5, straight),
              2 * leg * (0.05 / 0.35 / units::kSpeedOfLight_m_per_s + 0.3 / 0.35 / 0.1e9), 1e-15);
  EXPECT_GT(f.timeAt(0.5, straight), f.timeAt(0.5, refracted));
  // On the ground both are the plain hyperbola.
  HyperbolaFitOptions ground = straight;
  ground.antenna_height_m = 0.0;
  EXPECT_NEAR(f.timeAt(0.5, ground), 2 * std::hypot(0.5, 0.3) / 0.1e9, 1e-15);
}

TEST(StraightAirGap, RecoversDepthAndVelocity) {
  const HyperbolaFitOptions o = lineAboveTheGround(HyperbolaFitOptions::AirGap::kStraight);
  const std::vector<HyperbolaPoint> pts = exactPicks({1.2, 0.3, 0.095, 0.0}, o);
  const HyperbolaFit fit = fitHyperbola(pts, o);
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.x0_m, 1.2, 1e-4);
  EXPECT_NEAR(fit.depth_m, 0.3, 1e-3);
  EXPECT_NEAR(fit.velocity_m_per_ns, 0.095, 1e-4);
  // The refracted model reads the same picks as a much slower soil (clay: critical angle 18 deg).
  const HyperbolaFitOptions refracted = lineAboveTheGround(HyperbolaFitOptions::AirGap::kRefracted);
  EXPECT_LT(fitHyperbola(pts, refracted).velocity_m_per_ns, 0.9 * 0.095);
}

}  // namespace
}  // namespace gprmap::detect
