// Kirchhoff and Stolt migration and back-projection imaging.

#include "gprmap/proc/migration.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fft.h"
#include "gprmap/core/error.h"
#include "gprmap/core/options.h"
#include "gprmap/core/parallel.h"
#include "gprmap/core/units.h"
#include "gprmap/proc/filters.h"

namespace gprmap::proc {
namespace {

std::optional<double> spacingOption(const MigrationOptions& o) {
  return o.trace_spacing_m > 0.0 ? std::optional<double>(o.trace_spacing_m) : std::nullopt;
}

/// Linear interpolation of a trace at fractional sample `x`; 0 outside.
inline float sampleAt(const float* tr, int n, double x) {
  if (x < 0.0 || x > n - 1) return 0.0f;
  const int i = std::min(static_cast<int>(x), n - 2);
  const float w = static_cast<float>(x - i);
  return tr[i] + w * (tr[i + 1] - tr[i]);
}

/// Diffraction summation onto the radargram's own grid. `weighted`: Kirchhoff (obliquity and
/// spreading weights on the time derivative); otherwise plain back-projection of the samples.
void diffractionSum(Radargram& rg, const MigrationOptions& o, bool weighted) {
  o.validate();
  const std::vector<double> x = traceDistances_m(rg, spacingOption(o));
  const int n = static_cast<int>(rg.samples());
  const int traces = static_cast<int>(rg.traces());
  const double v = o.velocity_m_per_ns * 1e9;  // m/s
  const double dt = rg.dt_s(), t_first = rg.timeZero_s();
  const double tan_max = std::tan(o.max_angle_deg * units::kPi / 180.0);

  Radargram in = rg;
  if (weighted) {  // time derivative (central difference): the 2D Kirchhoff wavelet correction
    for (int t = 0; t < traces; ++t) {
      const float* src = rg.trace(t);
      float* dst = in.trace(t);
      for (int s = 1; s + 1 < n; ++s) dst[s] = 0.5f * (src[s + 1] - src[s - 1]);
      dst[0] = dst[n - 1] = 0.0f;
    }
  }
  // For each output trace, loop over the input traces inside the largest aperture and, for each,
  // over the output samples whose aperture reaches it: the hyperbola's time grows with t0, so
  // the samples it reads run forwards through the input trace.
  const double t_last = t_first + (n - 1) * dt;
  parallelFor(traces, 0, [&](int out_trace) {
    std::vector<double> acc(static_cast<std::size_t>(n), 0.0);
    const double x0 = x[out_trace];
    const double reach = 0.5 * v * std::max(0.0, t_last) * tan_max;
    const auto lo = static_cast<int>(std::lower_bound(x.begin(), x.end(), x0 - reach) - x.begin());
    const auto hi = static_cast<int>(std::upper_bound(x.begin(), x.end(), x0 + reach) - x.begin());
    const int s_positive = std::max(0, static_cast<int>(std::floor(-t_first / dt)) + 1);
    for (int i = lo; i < hi; ++i) {
      const double dx = x[i] - x0;
      const double c = 4.0 * dx * dx / (v * v);
      const double t0_min = 2.0 * std::fabs(dx) / (v * tan_max);  // inside the aperture from here
      const int s0 = std::max(s_positive, static_cast<int>(std::ceil((t0_min - t_first) / dt)));
      const float* tr = in.trace(i);
      for (int s = s0; s < n; ++s) {
        const double t0 = t_first + s * dt;
        const double t = std::sqrt(t0 * t0 + c);
        const double idx = (t - t_first) / dt;
        if (idx >= n - 1) break;  // later samples read further still
        const int k = static_cast<int>(idx);
        const double a = tr[k] + (idx - k) * (tr[k + 1] - tr[k]);
        acc[static_cast<std::size_t>(s)] += weighted ? a * t0 / (t * std::sqrt(t * 1e9)) : a;
      }
    }
    float* out = rg.trace(out_trace);
    for (int s = 0; s < n; ++s) out[s] = static_cast<float>(acc[static_cast<std::size_t>(s)]);
  });
}

}  // namespace

void MigrationOptions::validate() const {
  options::requirePositive("migration", "velocity_m_per_ns", velocity_m_per_ns);
  if (!(velocity_m_per_ns <= 0.3)) {
    throw ConfigError(
        fmt::format("migration.velocity_m_per_ns must not exceed the speed of light "
                    "(0.3 m/ns), got {}",
                    velocity_m_per_ns));
  }
  options::requireInRange("migration", "max_angle_deg", max_angle_deg, 1.0, 89.0);
  options::requireNonNegative("migration", "trace_spacing_m", trace_spacing_m);
}

void kirchhoffMigration(Radargram& rg, const MigrationOptions& o) { diffractionSum(rg, o, true); }

void backProjection(Radargram& rg, const MigrationOptions& o) { diffractionSum(rg, o, false); }

void stoltMigration(Radargram& rg, const MigrationOptions& o) {
  o.validate();
  const std::vector<double> x = traceDistances_m(rg, spacingOption(o));
  const int nt = static_cast<int>(rg.samples()), nx = static_cast<int>(rg.traces());
  const double dx = nx > 1 ? (x.back() - x.front()) / (nx - 1) : 1.0;
  for (int i = 1; i < nx; ++i) {
    if (std::fabs((x[i] - x[i - 1]) - dx) > 0.01 * dx) {
      throw ConfigError(
          fmt::format("{}: Stolt migration needs evenly spaced traces (trace {} is "
                      "{:.4g} m from its neighbour, the mean spacing is {:.4g} m); "
                      "run interpolate_traces first",
                      rg.provenance().source_path, i, x[i] - x[i - 1], dx));
    }
  }
  const int ft = detail::fastFftSize(2 * nt), fx = detail::fastFftSize(2 * nx);
  detail::Fft2d forward(fx, ft, FFTW_FORWARD), backward(fx, ft, FFTW_BACKWARD);
  std::complex<float>* a = forward.data();
  std::fill(a, a + static_cast<std::size_t>(fx) * ft, std::complex<float>(0.0f));
  for (int i = 0; i < nx; ++i) {
    const float* tr = rg.trace(i);
    for (int s = 0; s < nt; ++s) a[static_cast<std::size_t>(i) * ft + s] = tr[s];
  }
  forward.execute();
  // Exploding reflector at half the velocity: output frequency w maps to input frequency
  // sign(w) sqrt(w^2 + (v/2 kx)^2), with Stolt's amplitude factor w / w_in. Sample 0 lies at
  // time tz (<= 0 after time-zero correction): the factor exp(-i w_in tz) moves time zero to
  // sample 0, where the output puts it.
  const double tz = rg.timeZero_s();
  const double vr = 0.5 * o.velocity_m_per_ns * 1e9;
  const double dw = 2.0 * units::kPi / (ft * rg.dt_s());
  const double dk = 2.0 * units::kPi / (fx * dx);
  std::complex<float>* b = backward.data();
  for (int ix = 0; ix < fx; ++ix) {
    const double kx = detail::signedBin(ix, fx) * dk;
    const std::complex<float>* row = a + static_cast<std::size_t>(ix) * ft;
    std::complex<float>* dst = b + static_cast<std::size_t>(ix) * ft;
    for (int iw = 0; iw < ft; ++iw) {
      const double w = detail::signedBin(iw, ft) * dw;
      if (w == 0.0) {
        dst[iw] = 0.0f;
        continue;
      }
      const double w_in = std::copysign(std::sqrt(w * w + vr * vr * kx * kx), w);
      const double bin = w_in / dw;  // signed fractional bin
      if (std::fabs(bin) >= ft / 2 - 1) {
        dst[iw] = 0.0f;
        continue;
      }
      const double pos = bin >= 0 ? bin : bin + ft;
      const int k0 = static_cast<int>(std::floor(pos));
      const float f = static_cast<float>(pos - k0);
      const std::complex<float> value = row[k0 % ft] * (1.0f - f) + row[(k0 + 1) % ft] * f;
      const std::complex<double> shift =
          std::polar(w / w_in / (static_cast<double>(fx) * ft), -w_in * tz);
      dst[iw] = value * std::complex<float>(shift);
    }
  }
  backward.execute();
  for (int i = 0; i < nx; ++i) {
    float* tr = rg.trace(i);
    for (int s = 0; s < nt; ++s) tr[s] = b[static_cast<std::size_t>(i) * ft + s].real();
  }
  rg.setTimeZero(0.0);
}

void BackProjectionGrid::validate() const {
  options::requirePositive("BackProjectionGrid", "dx_m", dx_m);
  options::requirePositive("BackProjectionGrid", "dz_m", dz_m);
  options::requireInRange("BackProjectionGrid", "nx", nx, 1, 100000);
  options::requireInRange("BackProjectionGrid", "nz", nz, 1, 100000);
}

Eigen::MatrixXf backProjectionImage(const Radargram& rg, double velocity_m_per_ns,
                                    const BackProjectionGrid& grid, std::optional<double> spacing) {
  grid.validate();
  MigrationOptions check;
  check.velocity_m_per_ns = velocity_m_per_ns;
  check.validate();
  const std::vector<double> x = traceDistances_m(rg, spacing);
  const int n = static_cast<int>(rg.samples());
  const double v = velocity_m_per_ns * 1e9;
  Eigen::MatrixXf image = Eigen::MatrixXf::Zero(grid.nz, grid.nx);
  for (int ix = 0; ix < grid.nx; ++ix) {
    const double px = grid.x0_m + ix * grid.dx_m;
    for (int iz = 0; iz < grid.nz; ++iz) {
      const double pz = grid.z0_m + iz * grid.dz_m;
      double sum = 0.0;
      for (std::size_t i = 0; i < rg.traces(); ++i) {
        const double t = 2.0 * std::hypot(px - x[i], pz) / v;
        sum += sampleAt(rg.trace(i), n, (t - rg.timeZero_s()) / rg.dt_s());
      }
      image(iz, ix) = static_cast<float>(sum);
    }
  }
  return image;
}

}  // namespace gprmap::proc
