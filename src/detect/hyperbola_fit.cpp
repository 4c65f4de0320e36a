#include "gprmap/detect/hyperbola_fit.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "gprmap/core/error.h"
#include "gprmap/core/options.h"

namespace gprmap::detect {
namespace {

constexpr int kMaxIterations = 100;
constexpr double kMinVelocity = 0.01e9, kMaxVelocity = 0.3e9;  // m/s

/// Parameters: x0 [m], z [m], v [m/s], r [m].
double model(const Eigen::Vector4d& p, double x, const HyperbolaFitOptions& o) {
  const double h = p(1) + p(3);
  const double a = std::hypot(x - 0.5 * o.offset_m - p(0), h),
               b = std::hypot(x + 0.5 * o.offset_m - p(0), h);
  return (a + b - 2.0 * p(3)) / p(2) + o.time_zero_s;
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
  const auto apex = std::min_element(pts.begin(), pts.end(),
                                     [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
  const double v0 = o.velocity_m_per_ns ? *o.velocity_m_per_ns * 1e9 : 0.1e9;
  Eigen::Vector4d p(apex->x_m, std::max(0.01, 0.5 * v0 * (apex->t_s - o.time_zero_s)), v0,
                    o.fit_radius ? 0.02 : 0.0);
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
