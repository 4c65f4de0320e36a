#pragma once
/// \file
/// The non-learned A-scan descriptor (the correlation baseline of the localizer): the trace after
/// DC removal and dewow, gated past the ground reflection, gained by a power of time (the soil's
/// texture, not the surface, is what identifies a place), resampled to a fixed length and scaled to
/// zero mean and unit norm, so that the dot product of two descriptors is their normalized
/// cross-correlation.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/core/radargram.h"

namespace gprmap::localize {

struct AscanDescriptorOptions {
  int length = 256;              ///< samples of the descriptor
  double gate_ns = 1.5;          ///< skipped after time zero: the direct wave and ground reflection
  double window_ns = 0.0;        ///< after the gate; 0 = to the end of the trace
  double gain_power = 1.0;       ///< samples times (t - t0)^power
  double dewow_window_ns = 0.0;  ///< 0 = 1.5 periods of the line's frequency (or 3 ns)
  void validate() const;         ///< throws ConfigError
};

/// A copy of the line with DC removed and dewowed over `dewow_window_ns` (0: 1.5 periods of the
/// antenna's frequency, or 3 ns when it is unknown): what every A-scan descriptor starts from.
Radargram conditionedForDescriptors(const Radargram& line, double dewow_window_ns = 0.0);

/// The descriptors of a line and what they are: `kind` names the method and the exact time window
/// ("ncc-ascan/1 gate_ns=1.5 window_ns=38.50 length=256 gain=1"), which the map keeps per survey so
/// that a query with another window (another time range or antenna setting) is refused rather than
/// matched wrongly. A different sample interval over the same window is resampled, not refused.
struct AscanDescriptors {
  std::vector<std::vector<float>> vectors;  ///< one per trace
  std::string kind;
};

/// How far a window given (AscanDescriptorOptions::window_ns, a NetVLAD image's window) may reach
/// past a trace's last sample (the correlation repeats the last value, back projection sees none
/// there): a time zero picked a little later than the map's leaves a trace up to a tenth of a
/// nanosecond short of the window that rounding its end down gave the map.
constexpr double kWindowOverrun_ns = 0.2;

/// The window a descriptor kind states ("... window_ns=12.70 ..."); nullopt when it states none.
std::optional<double> descriptorWindow_ns(const std::string& kind);

/// Descriptors of every trace of a line, `time_zero_s` being the pulse's departure on the data's
/// time axis (Radargram::timeZero_s is the recording time of sample 0). Throws FormatError naming
/// `what` when the gated window does not fit the trace (a given window: within kWindowOverrun_ns).
AscanDescriptors correlationDescriptors(const Radargram& line, double time_zero_s,
                                        const AscanDescriptorOptions& options,
                                        const std::string& what);

/// Normalized cross-correlation of two descriptors allowing a shift of up to `max_lag` samples
/// either way (antenna height changes shift the trace in time); the best over the lags.
double bestCorrelation(const std::vector<float>& a, const std::vector<float>& b, int max_lag);

}  // namespace gprmap::localize
