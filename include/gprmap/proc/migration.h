#pragma once
/// \file
/// Migration and imaging for a known propagation velocity: Kirchhoff (diffraction summation) and
/// Stolt (f-k) migration, both returning a radargram on the input's time grid (depth z = v t / 2,
/// t from time zero), and back-projection images on a depth grid (the basis of the localization
/// descriptors). Zero-offset geometry: apply time-zero correction first.

#include <Eigen/Core>
#include <optional>

#include "gprmap/core/radargram.h"

namespace gprmap::proc {

struct MigrationOptions {
  double velocity_m_per_ns = 0.1;  ///< propagation velocity in the ground
  /// Kirchhoff only: largest angle from the vertical that contributes [deg].
  double max_angle_deg = 60.0;
  /// Trace spacing when the radargram has no positions [m]; 0 = use positions / stated spacing.
  double trace_spacing_m = 0.0;
  void validate() const;
};

/// Kirchhoff migration: every output sample sums the input along its diffraction hyperbola
/// t(x) = sqrt(t0^2 + 4 (x - x0)^2 / v^2), weighted by the obliquity t0 / t and 1 / sqrt(t), after
/// a time derivative of the input (the 2D wavelet correction).
void kirchhoffMigration(Radargram& rg, const MigrationOptions& options);

/// Stolt f-k migration: 2D FFT, mapping of each frequency to the vertical wavenumber of the
/// exploding-reflector model with velocity v / 2, inverse FFT. Traces must be evenly spaced. The
/// output has time zero at its first sample.
void stoltMigration(Radargram& rg, const MigrationOptions& options);

/// Back-projection image on a regular grid: pixel (iz, ix) at depth z0 + iz dz below time zero
/// and distance x0 + ix dx along the line sums every trace's sample at the two-way time
/// 2 sqrt((x - x_trace)^2 + z^2) / v (linear interpolation). Rows are depths, columns distances.
struct BackProjectionGrid {
  double x0_m = 0.0, dx_m = 0.01;
  int nx = 0;
  double z0_m = 0.0, dz_m = 0.01;
  int nz = 0;
  void validate() const;
};
Eigen::MatrixXf backProjectionImage(const Radargram& rg, double velocity_m_per_ns,
                                    const BackProjectionGrid& grid,
                                    std::optional<double> trace_spacing_m = std::nullopt);

/// Back-projection onto the radargram's own grid (columns at its traces, rows at depths
/// v t / 2 of its samples): the step form used in processing chains.
void backProjection(Radargram& rg, const MigrationOptions& options);

}  // namespace gprmap::proc
