#pragma once
/// \file
/// `Radargram`: one GPR line (a B-scan, or a single A-scan when it has one trace) as every reader,
/// the simulator and the processing steps see it.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace gprmap {

/// Facts about the antenna pair that recorded (or simulated) the line.
struct AntennaInfo {
  std::string name;                    ///< e.g. "400MHz", "Hertzian dipole"
  std::optional<double> frequency_hz;  ///< centre frequency, when known
  std::optional<double> separation_m;  ///< Tx-Rx offset, when known
  /// The pulse's departure on the data's time axis (sample index times dt), where the source
  /// states it: gprmap's fast-mode simulations, which record no direct wave to find it from.
  std::optional<double> pulse_departure_s;
};

/// Where the data came from, so that every later product can name its sources.
struct Provenance {
  std::string source_path;  ///< file the line was read from or the model it was simulated from
  std::string format;       ///< "gprMax HDF5", "DZT", "simulated", ...
  std::string software;     ///< writer of the source, e.g. "gprMax 3.1.7" or "gprmap 0.1.0"
  std::string title;        ///< free-text title or description carried by the source
};

/// A GNSS fix attached to a trace (WGS84).
struct GnssFix {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  ///< as the receiver reported it (usually above mean sea level)
  std::optional<double> time_of_day_s;  ///< UTC seconds since midnight, when known
};

/// Position of one trace in the line's own frame (metres). For simulated lines this is the model
/// frame (x along the domain, y up); for real lines the survey frame of the file, if any.
struct TracePosition {
  Eigen::Vector3d tx_m = Eigen::Vector3d::Zero();  ///< transmitter
  Eigen::Vector3d rx_m = Eigen::Vector3d::Zero();  ///< receiver
  /// Midpoint between transmitter and receiver, the usual position of a trace.
  Eigen::Vector3d midpoint_m() const { return 0.5 * (tx_m + rx_m); }
};

/// Samples x traces of float32 amplitudes with their time axis, positions and provenance.
/// Storage is trace-major: all samples of trace 0, then trace 1, ... so that a trace is contiguous.
/// Not thread safe for concurrent modification; concurrent reads are fine.
class Radargram {
 public:
  Radargram() = default;
  /// Zero-filled radargram of the given size with sample interval dt_s (> 0).
  Radargram(std::size_t samples, std::size_t traces, double dt_s);

  std::size_t samples() const { return samples_; }
  std::size_t traces() const { return traces_; }
  double dt_s() const { return dt_s_; }
  void setDt(double dt_s);
  /// Recording time of sample 0 relative to the transmit pulse; t(s) = time_zero_s + s * dt_s.
  double timeZero_s() const { return time_zero_s_; }
  void setTimeZero(double time_zero_s) { time_zero_s_ = time_zero_s; }
  /// Length of a trace in time: samples * dt.
  double timeWindow_s() const { return static_cast<double>(samples_) * dt_s_; }

  float& at(std::size_t sample, std::size_t trace) { return data_[trace * samples_ + sample]; }
  float at(std::size_t sample, std::size_t trace) const { return data_[trace * samples_ + sample]; }
  float* trace(std::size_t t) { return data_.data() + t * samples_; }
  const float* trace(std::size_t t) const { return data_.data() + t * samples_; }
  const std::vector<float>& data() const { return data_; }
  std::vector<float>& data() { return data_; }

  /// Per-trace positions; empty when the source knows none, else one per trace.
  std::vector<TracePosition>& positions() { return positions_; }
  const std::vector<TracePosition>& positions() const { return positions_; }
  /// Per-trace GNSS fixes; empty when the source has none, else one per trace.
  std::vector<GnssFix>& gnss() { return gnss_; }
  const std::vector<GnssFix>& gnss() const { return gnss_; }
  /// Nominal distance between traces [m], when the file states it.
  std::optional<double>& traceSpacing_m() { return trace_spacing_m_; }
  const std::optional<double>& traceSpacing_m() const { return trace_spacing_m_; }
  AntennaInfo& antenna() { return antenna_; }
  const AntennaInfo& antenna() const { return antenna_; }
  Provenance& provenance() { return provenance_; }
  const Provenance& provenance() const { return provenance_; }

  /// Distance of every trace along the line [m]: the cumulative horizontal distance between trace
  /// midpoints when there are positions (that are not all equal), else the trace index times the
  /// stated trace spacing; nothing when the line knows neither.
  std::optional<std::vector<double>> alongLineDistances_m() const;

  /// Traces [first, first + count) as a radargram of their own: samples, time axis, antenna,
  /// trace spacing and those traces' positions and fixes. Throws ConfigError when the range is not
  /// inside the radargram.
  Radargram tracesCopy(std::size_t first, std::size_t count) const;

  /// Largest absolute sample value (0 for an empty radargram).
  float maxAbs() const;
  /// Checks the invariants (data size, dt > 0, positions and fixes empty or one per trace); throws
  /// gprmap::FormatError naming `what` otherwise.
  void validate(const std::string& what) const;
  /// Throws gprmap::FormatError("<what>: sample S of trace T is not a finite number") at the
  /// first NaN or infinity: no processing means anything with one.
  void requireFiniteSamples(const std::string& what) const;

 private:
  std::size_t samples_ = 0;
  std::size_t traces_ = 0;
  double dt_s_ = 0.0;
  double time_zero_s_ = 0.0;
  std::vector<float> data_;
  std::vector<TracePosition> positions_;
  std::vector<GnssFix> gnss_;
  std::optional<double> trace_spacing_m_;
  AntennaInfo antenna_;
  Provenance provenance_;
};

}  // namespace gprmap
