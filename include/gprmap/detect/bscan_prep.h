#pragma once
/// \file
/// What both detectors and the physical fit work on: a B-scan conditioned for finding hyperbolas,
/// with its geometry (trace distances, Tx-Rx offset, time zero) and the network's image.
///
/// Conditioning, in order: DC removal, dewow, subtraction of the interquartile mean trace (the
/// direct wave and flat banding go; unlike the mean it is not pulled by a hyperbola that spans
/// much of a short line, and unlike the median it stays smooth in time). The envelope is that of
/// the conditioned data; reflection times are picked on it. A time gain `row_gain` brings every
/// time row to unit RMS across the line (smoothed over two periods, at most 60 dB); the image and
/// the classical detector's threshold use it.
///
/// The image resamples time to `rows_per_period` rows per period of the dominant frequency, so
/// that wavelets look alike whatever the antenna, and the line to columns `column_spacing_m_mhz`
/// / f apart (linear between traces), so that a hyperbola's shape in pixels depends on the
/// soil's velocity only (its slope is 2 / v in time per distance: rows per column =
/// 2 rows_per_period column_spacing_m_mhz / v), not on the antenna's frequency or trace spacing.
/// Two channels: the conditioned amplitude and its envelope, both scaled by 1/4 and clipped to [-1,
/// 1].

#include <optional>
#include <vector>

#include "gprmap/core/radargram.h"

namespace gprmap::detect {

struct BscanPrepOptions {
  std::optional<double> trace_spacing_m;  ///< replaces the file's positions, spacing and fixes
  std::optional<double> frequency_hz;     ///< else the antenna's, else the spectrum's peak
  std::optional<double> offset_m;         ///< Tx-Rx separation; else the antenna's, else positions
  /// Time of the pulse's departure on the data's time axis [ns]; else the file's statement
  /// (AntennaInfo::pulse_departure_s: fast-mode simulations); else picked on the direct wave: its
  /// envelope peak on the mean trace less the offset's air time.
  std::optional<double> time_zero_ns;
  /// Antenna height above the ground [m]: the air time 2 h / c is taken out of the fit, so that
  /// depths are below the ground surface.
  double antenna_height_m = 0.0;
  /// How much later than a reflection's arrival its envelope peaks, where reflection times are
  /// picked [periods of the dominant frequency]. Measured: the apexes picked on fast-mode
  /// simulations lie 0.18 periods (median) after their labelled arrival; on gprMax's own clay
  /// B-scan at its known velocity the steel pipe's, the stone's and the board's lie 0.15-0.36 ns
  /// (0.12-0.29 periods) after their tops (the air-filled PVC pipe's 0.76 ns).
  /// 0.12, chosen on training scenes 0-11 and the seed-111 scenes (models/parnet.md, "Envelope
  /// lag"). The physical fit takes it out of the picked times.
  double pick_lag_periods = 0.12;
  double rows_per_period = 6.0;
  /// Image column spacing times the dominant frequency [m MHz]: 16 = 2 cm at 800 MHz. 0 = one
  /// column per trace.
  double column_spacing_m_mhz = 16.0;
  void validate() const;
};

struct PreparedBscan {
  Radargram conditioned;        ///< see the file comment; same axes as the input
  std::vector<float> envelope;  ///< samples x traces, trace-major like Radargram
  std::vector<float> row_gain;  ///< per sample
  std::vector<double> x_m;      ///< distance of every trace along the line
  double offset_m = 0.0;
  double time_zero_s = 0.0;  ///< pulse departure on the data's time axis
  double frequency_hz = 0.0;
  double antenna_height_m = 0.0;
  double trace_spacing_m = 0.0;  ///< median spacing of x_m
  /// Envelope peak less arrival of a reflection [s] (BscanPrepOptions::pick_lag_periods).
  double pick_lag_s = 0.0;

  // The network image: rows x cols per channel, row-major, channel-major.
  int rows = 0, cols = 0;
  double row_dt_s = 0.0;
  double column_traces = 1.0;  ///< traces per image column
  std::vector<float> image;

  /// Time zero of the picked reflection times [s]: the pulse's departure plus the envelope's lag.
  double pickedTimeZero_s() const { return time_zero_s + pick_lag_s; }
  float envelopeAt(std::size_t sample, std::size_t trace) const {
    return envelope[trace * conditioned.samples() + sample];
  }
  /// Image row of a data time [s] and back.
  double rowOfTime(double t_s) const { return t_s / row_dt_s; }
  double timeOfRow(double row) const { return row * row_dt_s; }
  /// Image column of a (fractional) trace index and back.
  double columnOfTrace(double trace) const { return trace / column_traces; }
  double traceOfColumn(double column) const { return column * column_traces; }
};

/// `b` without its data (conditioned traces, envelope, network image): what depths need of it
/// once the detections are made (trace positions, offset, time zero, frequency, antenna height).
/// `keep_image`: the network image stays, for the apex classifier's patches of detections that
/// wait for the survey's velocity (HyperbolaDetector::applySurveyVelocity).
PreparedBscan withoutData(PreparedBscan b, bool keep_image = false);

/// Whether any sample of `rg` is non-zero (prepareBscan refuses a radargram without any).
bool hasSignal(const Radargram& rg);

/// Conditions `raw`. Throws FormatError naming `what` for data a detector cannot use: fewer than 8
/// traces or 16 samples, non-finite samples, or all zeros (no signal at all).
PreparedBscan prepareBscan(const Radargram& raw, const BscanPrepOptions& options,
                           const std::string& what);

/// The traces' distances along the line as the file gives them: its positions or stated spacing,
/// else its GNSS fixes (one a trace; each step the horizontal distance between consecutive fixes);
/// none where it gives neither. What prepareBscan uses when no spacing is given.
std::optional<std::vector<double>> fileAlongLineDistances_m(const Radargram& raw);

/// Median of the steps between consecutive distances in `x_m` (absolute); 0 for fewer than two.
double medianSpacing(const std::vector<double>& x_m);

/// Distance along the line at a fractional trace index (linear between traces, clamped to the
/// line's ends); `x_m` holds one distance per trace, at least two.
double distanceAtTrace(const std::vector<double>& x_m, double trace);

/// Time of the pulse's departure on the data's time axis [s], picked on the direct wave: the
/// envelope peak of the mean trace less the Tx-Rx offset's air time (what prepareBscan uses when
/// no time zero is given).
double directWaveTimeZero_s(const Radargram& raw, double offset_m);

/// Dominant frequency of the line [Hz]: the peak of the mean amplitude spectrum of its traces.
double dominantFrequency_hz(const Radargram& rg);

}  // namespace gprmap::detect
