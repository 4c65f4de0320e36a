#pragma once
/// \file
/// The physical fit of a reflection hyperbola. For a pipe of radius r whose top lies at depth z
/// below the antennas and whose axis crosses the line at x0, with Tx and Rx s apart along the
/// line and a velocity v, the two-way time at the trace midpoint x is
///   t(x) = (sqrt((x - s/2 - x0)^2 + (z + r)^2) + sqrt((x + s/2 - x0)^2 + (z + r)^2) - 2 r) / v +
///   t0
/// (exact for s = 0, the usual approximation for a small offset); r = 0 is a point diffractor.
/// With antennas above the ground each square root becomes the leg's travel time through the air
/// gap and the soil (see `antenna_height_m`), by one of two models (`AirGap`): the refracted ray
/// (beyond the critical angle the first arrival runs mostly in the air) or the straight one (for
/// antennas much closer to the ground than a wavelength, as full-wave simulations show).
/// Time zero t0 comes from the processing (the moment the pulse leaves the Tx).

#include <optional>
#include <vector>

namespace gprmap::detect {

struct HyperbolaPoint {
  double x_m = 0.0;  ///< trace midpoint along the line
  double t_s = 0.0;  ///< two-way time of the reflection on the time axis of the data
};

struct HyperbolaFitOptions {
  double offset_m = 0.0;     ///< Tx-Rx separation s
  double time_zero_s = 0.0;  ///< t0
  /// Antennas this high above a flat ground [m]: each leg is the refracted ray through the air
  /// gap (Fermat), so that z is the depth below the ground. 0 = ground-coupled.
  double antenna_height_m = 0.0;
  /// How a leg crosses the air gap: refracted at the ground (Fermat, ray optics), or along the
  /// straight line from the antenna to the reflector, the part above the ground at c (what an
  /// antenna much closer to the ground than a wavelength sees: it is coupled into the ground).
  enum class AirGap { kRefracted, kStraight };
  AirGap air_gap = AirGap::kRefracted;
  bool fit_radius = false;                  ///< fit r as well (needs a wide aperture); else r = 0
  std::optional<double> velocity_m_per_ns;  ///< given velocity: fit x0, z (and r) only
  void validate() const;
};

struct HyperbolaFit {
  double x0_m = 0.0, depth_m = 0.0, velocity_m_per_ns = 0.0, radius_m = 0.0;
  /// One-sigma uncertainties from the residuals and the fit's covariance.
  double x0_sigma_m = 0.0, depth_sigma_m = 0.0, velocity_sigma_m_per_ns = 0.0, radius_sigma_m = 0.0;
  double rms_residual_s = 0.0;
  bool converged = false;
  /// Model time at midpoint x [s].
  double timeAt(double x_m, const HyperbolaFitOptions& options) const;
};

/// Levenberg-Marquardt fit of the model to at least 4 points (ConfigError with fewer). Starts
/// from the earliest point as apex and v = 0.1 m/ns unless a velocity is given.
HyperbolaFit fitHyperbola(const std::vector<HyperbolaPoint>& points,
                          const HyperbolaFitOptions& options);

}  // namespace gprmap::detect
