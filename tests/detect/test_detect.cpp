// The physical hyperbola fit against known answers (the start of the detect module).

#include <gtest/gtest.h>

#include <cmath>

#include "gprmap/core/error.h"
#include "gprmap/core/units.h"
#include "gprmap/detect/hyperbola_fit.h"
#include "gprmap/detect/labelled_lines.h"

namespace gprmap::detect {
namespace {

TEST(HyperbolaFit, RecoversTheParametersOfAnExactHyperbola) {
  HyperbolaFitOptions o;
  o.offset_m = 0.05;
  o.time_zero_s = 1.5e-9;
  const HyperbolaFit truth{0.8, 0.3, 0.12, 0.0};
  std::vector<HyperbolaPoint> pts;
  for (int i = 0; i < 30; ++i) {
    const double x = 0.4 + 0.03 * i;
    pts.push_back({x, truth.timeAt(x, o)});
  }
  const HyperbolaFit fit = fitHyperbola(pts, o);
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.x0_m, 0.8, 1e-4);
  EXPECT_NEAR(fit.depth_m, 0.3, 1e-4);
  EXPECT_NEAR(fit.velocity_m_per_ns, 0.12, 1e-5);
  EXPECT_LT(fit.rms_residual_s, 1e-13);
  EXPECT_THROW(fitHyperbola({pts.begin(), pts.begin() + 3}, o), ConfigError);
}

// The model's times against the formula written out here, not through the fit's code:
// t(x) = (sqrt((x - x0 - s/2)^2 + (z + r)^2) + sqrt((x - x0 + s/2)^2 + (z + r)^2) - 2 r) / v + t0.
TEST(HyperbolaFit, ModelTimesAreTheTwoLegsOfTheOffsetAntennasPlusTimeZero) {
  HyperbolaFitOptions o;
  o.offset_m = 0.05;
  o.time_zero_s = 1.5e-9;
  const double x0 = 0.8, z = 0.3, v = 0.12e9, r = 0.04, s = 0.05, t0 = 1.5e-9;
  for (const double x : {0.8, 0.83, 1.1, 0.2}) {
    const double h = z + r;
    const double expected =
        (std::hypot(x - x0 - s / 2, h) + std::hypot(x - x0 + s / 2, h) - 2 * r) / v + t0;
    EXPECT_NEAR((HyperbolaFit{x0, z, 0.12, r}.timeAt(x, o)), expected, 1e-16) << x;
    const double point = (std::hypot(x - x0 - s / 2, z) + std::hypot(x - x0 + s / 2, z)) / v + t0;
    EXPECT_NEAR((HyperbolaFit{x0, z, 0.12, 0.0}.timeAt(x, o)), point, 1e-16) << x;
  }
}

TEST(HyperbolaFit, RadiusAndAGivenVelocityWithNoise) {
  HyperbolaFitOptions o;
  o.offset_m = 0.0;
  o.time_zero_s = 0.0;
  o.fit_radius = true;
  const HyperbolaFit truth{1.0, 0.5, 0.1, 0.08};
  std::vector<HyperbolaPoint> pts;
  for (int i = 0; i <= 60; ++i) {
    const double x = 0.4 + 0.02 * i;
    const double noise = 2e-12 * std::sin(12.9898 * i);  // +-2 ps, deterministic
    pts.push_back({x, truth.timeAt(x, o) + noise});
  }
  const HyperbolaFit fit = fitHyperbola(pts, o);
  EXPECT_NEAR(fit.x0_m, 1.0, 1e-3);
  EXPECT_NEAR(fit.depth_m, 0.5, 0.01);
  EXPECT_NEAR(fit.velocity_m_per_ns, 0.1, 0.002);
  EXPECT_NEAR(fit.radius_m, 0.08, 0.03);
  EXPECT_GT(fit.depth_sigma_m, 0.0);
  HyperbolaFitOptions fixed = o;
  fixed.fit_radius = false;
  fixed.velocity_m_per_ns = 0.1;
  const HyperbolaFit point = fitHyperbola(pts, fixed);
  EXPECT_DOUBLE_EQ(point.velocity_m_per_ns, 0.1);
  EXPECT_NEAR(point.x0_m, 1.0, 2e-3);
}

// A label's near-apex part: the run of its curve within the moveout, ends as keypoints.
TEST(LabelledLines, NearApexPartKeepsTheRunWithinTheMoveout) {
  HyperbolaLabel label;
  label.apex = {50.0, 10.0};
  label.left = {0.0, 35.0};
  label.right = {100.0, 35.0};
  label.box = {0.0, 100.0, 10.0, 35.0};
  for (int t = 0; t <= 100; ++t)
    label.curve.push_back({double(t), 10.0 + 0.01 * (t - 50) * (t - 50)});
  const HyperbolaLabel part = nearApexPart(label, 1.0);
  EXPECT_DOUBLE_EQ(part.left.trace, 40.0);
  EXPECT_DOUBLE_EQ(part.right.trace, 60.0);
  EXPECT_DOUBLE_EQ(part.left.time_ns, 11.0);
  EXPECT_DOUBLE_EQ(part.box.trace_min, 40.0);
  EXPECT_DOUBLE_EQ(part.box.trace_max, 60.0);
  EXPECT_DOUBLE_EQ(part.box.time_min_ns, 10.0);
  EXPECT_DOUBLE_EQ(part.box.time_max_ns, 11.0);
  EXPECT_DOUBLE_EQ(part.apex.trace, 50.0);
  // The line's end cuts the run: the end keypoint is the last trace.
  label.curve.resize(56);
  EXPECT_DOUBLE_EQ(nearApexPart(label, 1.0).right.trace, 55.0);
  // Without a curve the label stands as it is.
  label.curve.clear();
  EXPECT_DOUBLE_EQ(nearApexPart(label, 1.0).left.trace, 0.0);
}

}  // namespace
}  // namespace gprmap::detect
