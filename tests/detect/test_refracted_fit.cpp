// The refracted-ray hyperbola model: antennas above the ground.

#include <gtest/gtest.h>

#include <cmath>

#include "gprmap/core/units.h"
#include "gprmap/detect/hyperbola_fit.h"

namespace gprmap::detect {
namespace {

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

TEST(RefractedFit, RecoversDepthAndVelocityWithTheAntennasAboveTheGround) {
  HyperbolaFitOptions o;
  o.offset_m = 0.05;
  o.time_zero_s = 1.0e-9;
  o.antenna_height_m = 0.02;
  const HyperbolaFit truth{1.2, 0.4, 0.08, 0.0};
  std::vector<HyperbolaPoint> pts;
  for (int i = 0; i < 50; ++i) {
    const double x = 0.7 + 0.02 * i;
    pts.push_back({x, truth.timeAt(x, o)});
  }
  const HyperbolaFit fit = fitHyperbola(pts, o);
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.x0_m, 1.2, 1e-4);
  EXPECT_NEAR(fit.depth_m, 0.4, 1e-3);
  EXPECT_NEAR(fit.velocity_m_per_ns, 0.08, 1e-4);
}

}  // namespace
}  // namespace gprmap::detect
