#include "gprmap/detect/hyperbola_fit.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "gprmap/core/error.h"
#include "gprmap/core/options.h"
#include "gprmap/core/units.h"

namespace gprmap::detect {
namespace {

constexpr int kMaxIterations = 100;
constexpr double kMinVelocity = 0.01e9, kMaxVelocity = 0.3e9;  // m/s

/// Travel time from an antenna `height` above a flat ground to a point `depth` below it and
/// `distance` away horizontally, the ray refracting at the ground (Fermat: the air part's
/// horizontal length u minimizes sqrt(u^2 + height^2) / c + sqrt((distance - u)^2 + depth^2) / v.
/// The derivative is increasing in u: Newton's method from the straight ray's crossing, kept
/// inside a shrinking bracket, converges in a few steps).
double refractedLeg_s(double distance, double depth, double height, double v) {
  distance = std::abs(distance);
  if (height <= 0.0) return std::hypot(distance, depth) / v;
  constexpr double c = units::kSpeedOfLight_m_per_s;
  double lo = 0.0, hi = distance;
  double u = distance * height / (height + depth);
  for (int i = 0; i < 50; ++i) {
    const double a = std::hypot(u, height), b = std::hypot(distance - u, depth);
    const double slope = u / (c * a) - (distance - u) / (v * b);
    (slope > 0 ? hi : lo) = u;
    const double curvature = height * height / (c * a * a * a) + depth * depth / (v * b * b * b);
    double next = u - slope / curvature;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) < 1e-13 || hi - lo < 1e-13) {
      u = next;
      break;
    }
    u = next;
  }
  return std::hypot(u, height) / c + std::hypot(distance - u, depth) / v;
}

/// The same leg along the straight line from the antenna to the point, the part above the
/// ground at the speed of light.
double straightLeg_s(double distance, double depth, double height, double v) {
  const double length = std::hypot(distance, depth + height);
  if (height <= 0.0) return length / v;
  return length * (height / (units::kSpeedOfLight_m_per_s * (depth + height)) +
                   depth / (v * (depth + height)));
}

double leg_s(double distance, double depth, double v, const HyperbolaFitOptions& o) {
  return o.air_gap == HyperbolaFitOptions::AirGap::kStraight
             ? straightLeg_s(distance, depth, o.antenna_height_m, v)
             : refractedLeg_s(distance, depth, o.antenna_height_m, v);
}

/// Parameters: x0 [m], z [m], v [m/s], r [m].
double model(const Eigen::Vector4d& p, double x, const HyperbolaFitOptions& o) {
  const double h = p(1) + p(3);
  const double a = leg_s(x - 0.5 * o.offset_m - p(0), h, p(2), o);
  const double b = leg_s(x + 0.5 * o.offset_m - p(0), h, p(2), o);
  return a + b - 2.0 * p(3) / p(2) + o.time_zero_s;
}

Eigen::Vector4d clampParameters(Eigen::Vector4d p) {
  p(1) = std::max(p(1), 1e-4);
  p(2) = std::clamp(p(2), kMinVelocity, kMaxVelocity);
  p(3) = std::clamp(p(3), 0.0, 2.0);
  return p;
}

}  // namespace

void HyperbolaFitOptions::validate() const {
  options::requireNonNegative("hyperbola fit", "offset_m", offset_m);
  options::requireNonNegative("hyperbola fit", "antenna_height_m", antenna_height_m);
  if (velocity_m_per_ns)
    options::requireInRange("hyperbola fit", "velocity_m_per_ns", *velocity_m_per_ns, 0.01, 0.3);
}

double HyperbolaFit::timeAt(double x, const HyperbolaFitOptions& o) const {
  return model(Eigen::Vector4d(x0_m, depth_m, velocity_m_per_ns * 1e9, radius_m), x, o);
}

HyperbolaFit fitHyperbola(const std::vector<HyperbolaPoint>& pts, const HyperbolaFitOptions& o) {
  o.validate();
  if (pts.size() < 4)
    throw ConfigError(fmt::format("a hyperbola fit needs at least 4 points, got {}", pts.size()));
  // Free parameters: x0, z, then v unless given, then r if asked for.
  std::vector<int> free = {0, 1};
  if (!o.velocity_m_per_ns) free.push_back(2);
  if (o.fit_radius) free.push_back(3);
  Eigen::Vector4d p;
  if (o.antenna_height_m > 0.0) {
    // Start from the straight-ray fit: the refracted model has a spurious minimum at very low
    // velocities (rays running through the air, then straight down) that a cold start can reach.
    HyperbolaFitOptions straight = o;
    straight.antenna_height_m = 0.0;
    const HyperbolaFit start = fitHyperbola(pts, straight);
    p = Eigen::Vector4d(start.x0_m, start.depth_m, start.velocity_m_per_ns * 1e9,
                        o.fit_radius ? std::max(start.radius_m, 0.02) : 0.0);
  } else {
    const auto apex = std::min_element(pts.begin(), pts.end(),
                                       [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    const double v0 = o.velocity_m_per_ns ? *o.velocity_m_per_ns * 1e9 : 0.1e9;
    p = Eigen::Vector4d(apex->x_m, std::max(0.01, 0.5 * v0 * (apex->t_s - o.time_zero_s)), v0,
                        o.fit_radius ? 0.02 : 0.0);
  }
  const int n = static_cast<int>(pts.size()), m = static_cast<int>(free.size());
  auto residuals = [&](const Eigen::Vector4d& q) {
    Eigen::VectorXd r(n);
    for (int i = 0; i < n; ++i) r(i) = model(q, pts[i].x_m, o) - pts[i].t_s;
    return r;
  };
  auto jacobian = [&](const Eigen::Vector4d& q) {
    Eigen::MatrixXd j(n, m);
    const double steps[4] = {1e-5, 1e-5, 1e3, 1e-5};
    for (int k = 0; k < m; ++k) {
      Eigen::Vector4d a = q, b = q;
      a(free[k]) += steps[free[k]];
      b(free[k]) -= steps[free[k]];
      j.col(k) = (residuals(a) - residuals(b)) / (2.0 * steps[free[k]]);
    }
    return j;
  };
  double lambda = 1e-3;
  Eigen::VectorXd r = residuals(p);
  double cost = r.squaredNorm();
  HyperbolaFit fit;
  for (int it = 0; it < kMaxIterations; ++it) {
    const Eigen::MatrixXd j = jacobian(p);
    const Eigen::MatrixXd jtj = j.transpose() * j;
    const Eigen::VectorXd g = j.transpose() * r;
    Eigen::MatrixXd a = jtj;
    a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-30);
    const Eigen::VectorXd delta = a.ldlt().solve(-g);
    Eigen::Vector4d trial = p;
    for (int k = 0; k < m; ++k) trial(free[k]) += delta(k);
    trial = clampParameters(trial);
    const Eigen::VectorXd rt = residuals(trial);
    if (rt.squaredNorm() < cost) {
      const double gain = cost - rt.squaredNorm();
      p = trial;
      r = rt;
      cost = rt.squaredNorm();
      lambda = std::max(1e-9, lambda / 3.0);
      if (gain < 1e-12 * cost + 1e-40) {
        fit.converged = true;
        break;
      }
    } else {
      lambda *= 4.0;
      if (lambda > 1e12) {
        fit.converged = true;  // no further descent: at a minimum
        break;
      }
    }
  }
  fit.x0_m = p(0);
  fit.depth_m = p(1);
  fit.velocity_m_per_ns = p(2) * 1e-9;
  fit.radius_m = p(3);
  fit.rms_residual_s = std::sqrt(cost / n);
  if (n > m) {
    const Eigen::MatrixXd j = jacobian(p);
    const Eigen::MatrixXd cov = (j.transpose() * j).inverse() * (cost / (n - m));
    for (int k = 0; k < m; ++k) {
      const double s = std::sqrt(std::max(0.0, cov(k, k)));
      if (free[k] == 0) fit.x0_sigma_m = s;
      if (free[k] == 1) fit.depth_sigma_m = s;
      if (free[k] == 2) fit.velocity_sigma_m_per_ns = s * 1e-9;
      if (free[k] == 3) fit.radius_sigma_m = s;
    }
  }
  return fit;
}

}  // namespace gprmap::detect
