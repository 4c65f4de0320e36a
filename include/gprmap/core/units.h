#pragma once
/// \file
/// Physical constants and unit conversions. Internally gprmap is SI throughout (metres, seconds,
/// S/m, F/m, H/m); names carry their unit (`dt_s`, `time_window_ns`, `frequency_hz`).

namespace gprmap::units {

/// Speed of light in vacuum [m/s] (exact, SI).
inline constexpr double kSpeedOfLight_m_per_s = 299792458.0;
/// Vacuum permeability [H/m] (CODATA 2018, the value gprMax uses).
inline constexpr double kMu0_H_per_m = 1.25663706212e-06;
/// Vacuum permittivity [F/m] (CODATA 2018, the value gprMax uses).
inline constexpr double kEps0_F_per_m = 8.8541878128e-12;
/// Impedance of free space [ohm], sqrt(mu0 / eps0).
inline constexpr double kZ0_ohm = 376.73031366686166;
inline constexpr double kPi = 3.14159265358979323846;

inline constexpr double nsToS(double t_ns) { return t_ns * 1e-9; }
inline constexpr double sToNs(double t_s) { return t_s * 1e9; }
inline constexpr double mhzToHz(double f_mhz) { return f_mhz * 1e6; }
inline constexpr double hzToMhz(double f_hz) { return f_hz * 1e-6; }

}  // namespace gprmap::units
