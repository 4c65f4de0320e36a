#pragma once
/// \file
/// The standard GPR processing steps, as GPRPy, ImpDAR, RGPR and readgssi practitioners know them.
/// Each works in place on a Radargram, takes an `Options` struct with documented defaults and
/// `validate()`, and throws ConfigError for impossible parameters. Times in ns, frequencies in
/// MHz, distances in metres, as the chain files name them. Thread safe on distinct radargrams.

#include <optional>
#include <string>

#include "gprmap/core/radargram.h"

namespace gprmap::proc {

/// Time-zero correction: picks the direct wave on the mean trace and removes the samples before
/// it, so that sample 0 is time zero (timeZero_s() becomes 0).
struct TimeZeroOptions {
  /// "first_break": first sample whose |amplitude| reaches `threshold` of the mean trace's peak;
  /// "peak": the sample of the mean trace's largest |amplitude| (the direct-wave peak).
  std::string method = "first_break";
  double threshold = 0.1;  ///< fraction of the peak, first_break only, in (0, 1]
  /// Time added after the pick [ns], e.g. the air travel time of the Tx-Rx offset, so that
  /// zero is the moment the pulse leaves the antenna (>= 0 moves zero earlier).
  double offset_ns = 0.0;
  void validate() const;
};
/// Returns the picked sample index (before trimming). A stated pulse departure
/// (AntennaInfo::pulse_departure_s) moves with the trimmed samples, or is dropped when they held
/// it.
std::size_t correctTimeZero(Radargram& rg, const TimeZeroOptions& options = {});

/// Dewow: subtracts a centred running mean of `window_ns` from every trace (removes the slowly
/// decaying "wow" of induction and saturation). 0 = automatic: 2 periods of the antenna frequency
/// when known, else 1/10 of the time window.
struct DewowOptions {
  double window_ns = 0.0;
  void validate() const;
};
void dewow(Radargram& rg, const DewowOptions& options = {});

/// Subtracts each trace's mean (DC offset).
void removeDc(Radargram& rg);

/// Background removal: subtracts the mean trace of the whole line (`window_traces` = 0) or of a
/// centred moving window of that many traces (horizontal banding and the direct wave go; point
/// reflectors stay).
struct BackgroundOptions {
  int window_traces = 0;
  void validate() const;
};
void removeBackground(Radargram& rg, const BackgroundOptions& options = {});

/// Automatic gain control: divides each sample by the RMS amplitude of a centred window.
struct AgcOptions {
  double window_ns = 10.0;
  void validate() const;
};
void agc(Radargram& rg, const AgcOptions& options = {});

/// Spreading and exponential compensation: gain(t) = (t / 1 ns)^power * exp(alpha * t), with t
/// from time zero, limited to `max_gain`.
struct SecOptions {
  double power = 1.0;
  double alpha_per_ns = 0.02;
  double max_gain = 1e4;
  void validate() const;
};
void secGain(Radargram& rg, const SecOptions& options = {});

/// Power-of-time gain: gain(t) = (t / 1 ns)^power, t from time zero (0 before it).
struct TpowOptions {
  double power = 1.0;
  void validate() const;
};
void tpowGain(Radargram& rg, const TpowOptions& options = {});

/// Zero-phase band-pass in the frequency domain: pass [low_mhz, high_mhz] with cosine tapers of
/// `taper` times the pass band's edges on each side.
struct BandpassOptions {
  double low_mhz = 0.0;
  double high_mhz = 0.0;
  double taper = 0.25;
  void validate() const;
};
void bandpass(Radargram& rg, const BandpassOptions& options);

/// Replaces every trace by its envelope, the magnitude of its analytic signal (Hilbert).
void envelope(Radargram& rg);

/// Resamples the line to traces `spacing_m` apart along its positions (midpoints; or along the
/// stated trace spacing when there are none), linearly between neighbouring traces. Positions and
/// GNSS fixes are interpolated likewise.
struct InterpolationOptions {
  double spacing_m = 0.0;
  void validate() const;
};
void interpolateTraces(Radargram& rg, const InterpolationOptions& options);

/// Distance of every trace along the line [m]: cumulative midpoint distance when the radargram
/// has positions, else trace index times the stated spacing; throws ConfigError when neither is
/// known and `fallback_spacing_m` is not given.
std::vector<double> traceDistances_m(const Radargram& rg,
                                     std::optional<double> fallback_spacing_m = std::nullopt);

}  // namespace gprmap::proc
