#include "gprmap/detect/physical_fit.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "gprmap/core/options.h"
#include "gprmap/core/units.h"
#include "gprmap/detect/hyperbola_fit.h"
#include "numeric.h"

namespace gprmap::detect {
namespace {

struct Pick {
  std::size_t trace = 0;
  double time_s = 0.0;
  float amplitude = 0.0f;
};

/// Envelope peak of `trace` within `half_window_s` of `guess_s`; nullopt when the largest value
/// sits on the window's edge (the reflection is elsewhere).
std::optional<Pick> pickNear(const PreparedBscan& b, std::size_t trace, double guess_s,
                             double half_window_s) {
  const double dt = b.conditioned.dt_s();
  const long n = static_cast<long>(b.conditioned.samples());
  const long lo = std::max(1l, std::lround((guess_s - half_window_s) / dt));
  const long hi = std::min(n - 2, std::lround((guess_s + half_window_s) / dt));
  if (hi - lo < 2) return std::nullopt;
  long best = lo;
  for (long s = lo; s <= hi; ++s)
    if (b.envelopeAt(s, trace) > b.envelopeAt(best, trace)) best = s;
  if (best == lo || best == hi) return std::nullopt;
  const double frac = parabolicPeakOffset(b.envelopeAt(best - 1, trace), b.envelopeAt(best, trace),
                                          b.envelopeAt(best + 1, trace));
  return Pick{trace, (double(best) + frac) * dt, b.envelopeAt(best, trace)};
}

/// The time in `trace` within `half_window_s` of `guess_s` where the waveform best matches the
/// template (samples of the apex trace centred on its pick): the maximum of the normalized
/// cross-correlation, refined by a parabola. nullopt when the best lag is on the window's edge or
/// the match is poor (correlation below 0.5).
std::optional<Pick> correlateNear(const PreparedBscan& b, std::size_t trace, double guess_s,
                                  double half_window_s, const std::vector<float>& templ) {
  const double dt = b.conditioned.dt_s();
  const long n = static_cast<long>(b.conditioned.samples());
  const long half = static_cast<long>(templ.size() / 2);
  const long lo = std::max(half, std::lround((guess_s - half_window_s) / dt));
  const long hi = std::min(n - 1 - half, std::lround((guess_s + half_window_s) / dt));
  if (hi - lo < 2) return std::nullopt;
  double templ_norm = 0.0;
  for (float v : templ) templ_norm += double(v) * v;
  const float* x = b.conditioned.trace(trace);
  std::vector<double> score(static_cast<std::size_t>(hi - lo + 1));
  for (long c = lo; c <= hi; ++c) {
    double dot = 0.0, norm = 0.0;
    for (long k = -half; k <= half; ++k) {
      const double v = x[c + k];
      dot += v * templ[static_cast<std::size_t>(k + half)];
      norm += v * v;
    }
    score[static_cast<std::size_t>(c - lo)] = dot / std::sqrt(std::max(norm * templ_norm, 1e-300));
  }
  const std::size_t best =
      static_cast<std::size_t>(std::max_element(score.begin(), score.end()) - score.begin());
  if (best == 0 || best + 1 == score.size() || score[best] < 0.5) return std::nullopt;
  const double frac = parabolicPeakOffset(score[best - 1], score[best], score[best + 1]);
  const long sample = lo + static_cast<long>(best);
  return Pick{trace, (double(sample) + frac) * dt, b.envelopeAt(sample, trace)};
}

/// Picks outward from the apex trace along `guess` (time in s of a fractional trace), stopping a
/// side after three traces in a row without a pick. The apex trace is picked on the envelope's
/// peak; the others by correlation with the apex trace's waveform.
std::vector<Pick> pickAlong(const PreparedBscan& b, double apex_trace, double first_trace,
                            double last_trace, const std::function<double(double)>& guess,
                            double half_window_s, const PhysicalFitOptions& options) {
  const long traces = static_cast<long>(b.conditioned.traces());
  const long apex = std::clamp(std::lround(apex_trace), 0l, traces - 1);
  const auto centre =
      pickNear(b, static_cast<std::size_t>(apex), guess(double(apex)), half_window_s);
  if (!centre) return {};
  std::vector<Pick> picks = {*centre};
  const double dt = b.conditioned.dt_s();
  const long half = std::max(2l, std::lround(0.75 / (b.frequency_hz * dt)));
  const long centre_sample = std::lround(centre->time_s / dt);
  if (centre_sample - half < 0 || centre_sample + half >= long(b.conditioned.samples())) return {};
  std::vector<float> templ;
  for (long k = -half; k <= half; ++k)
    templ.push_back(b.conditioned.at(static_cast<std::size_t>(centre_sample + k),
                                     static_cast<std::size_t>(apex)));
  const float floor = static_cast<float>(options.min_relative_amplitude) * centre->amplitude;
  for (int dir : {-1, 1}) {
    int misses = 0;
    Pick last = *centre;
    const long end = dir < 0 ? std::max(0l, std::lround(std::floor(first_trace)))
                             : std::min(traces - 1, std::lround(std::ceil(last_trace)));
    for (long t = apex + dir; dir < 0 ? t >= end : t <= end; t += dir) {
      // The guess moves with the previous pick, so that a shape the guess misses is followed.
      const double previous = last.time_s - guess(double(last.trace));
      const auto p = correlateNear(b, static_cast<std::size_t>(t), guess(double(t)) + previous,
                                   half_window_s, templ);
      if (p && p->amplitude >= floor) {
        picks.push_back(*p);
        last = *p;
        misses = 0;
      } else if (++misses >= 3) {
        break;
      }
    }
  }
  return picks;
}

/// Fractional trace index of along-line distance `x` (x_m increasing or decreasing).
double traceOfDistance(const std::vector<double>& x_m, double x) {
  const bool increasing = x_m.back() >= x_m.front();
  for (std::size_t k = 0; k + 1 < x_m.size(); ++k) {
    const double a = x_m[k], b = x_m[k + 1];
    if ((increasing && x >= a && x <= b) || (!increasing && x <= a && x >= b))
      return double(k) + (b != a ? (x - a) / (b - a) : 0.0);
  }
  const bool before = increasing ? x < x_m.front() : x > x_m.front();
  return before ? 0.0 : double(x_m.size() - 1);
}

std::vector<HyperbolaPoint> fitPoints(const PreparedBscan& b, const std::vector<Pick>& picks) {
  std::vector<HyperbolaPoint> points;
  for (const Pick& p : picks) points.push_back({b.x_m[p.trace], p.time_s});
  return points;
}

/// The fit model's geometry of the B-scan: offset, time zero, antenna height. Picked times lag
/// the arrivals by the envelope's lag: to the model, time zero is that much later.
HyperbolaFitOptions geometryOf(const PreparedBscan& b) {
  HyperbolaFitOptions o;
  o.offset_m = b.offset_m;
  o.time_zero_s = b.pickedTimeZero_s();
  o.antenna_height_m = b.antenna_height_m;
  return o;
}

constexpr double kMaxVelocity_m_per_ns = 0.3;

/// The fit ran to the fastest velocity it allows: the picks curve less than any soil's hyperbola.
bool ranToFastestVelocity(const HyperbolaFit& f) {
  return f.velocity_m_per_ns >= kMaxVelocity_m_per_ns * (1 - 1e-6);
}

bool plausible(const HyperbolaFit& f) {
  return f.converged && f.velocity_m_per_ns > 0.01 && f.velocity_m_per_ns < kMaxVelocity_m_per_ns &&
         f.depth_m > 0;
}

/// A reflection flatter than any soil's hyperbola (the point fit ran to the fastest velocity): a
/// flat reflector's top, such as a board's. Its apex is the middle of the picks that stay within
/// a tenth of a period of the earliest (times median-filtered over three traces against single
/// bad picks); the detection is unfitted: its depth comes from the line's velocity.
std::optional<Detection> flatReflection(const PreparedBscan& b, const Candidate& c,
                                        std::vector<Pick> picks,
                                        const PhysicalFitOptions& options) {
  if (static_cast<int>(picks.size()) < options.min_picks) return std::nullopt;
  std::sort(picks.begin(), picks.end(),
            [](const Pick& a, const Pick& p) { return a.trace < p.trace; });
  std::vector<double> time(picks.size());
  for (std::size_t i = 0; i < picks.size(); ++i) {
    double three[3] = {picks[i > 0 ? i - 1 : i].time_s, picks[i].time_s,
                       picks[i + 1 < picks.size() ? i + 1 : i].time_s};
    std::sort(three, three + 3);
    time[i] = three[1];
  }
  const std::size_t earliest =
      static_cast<std::size_t>(std::min_element(time.begin(), time.end()) - time.begin());
  const double level = time[earliest] + 0.1 / b.frequency_hz;
  const auto joined = [&](std::size_t i) { return picks[i + 1].trace - picks[i].trace <= 2; };
  std::size_t lo = earliest, hi = earliest;
  while (lo > 0 && time[lo - 1] <= level && joined(lo - 1)) --lo;
  while (hi + 1 < picks.size() && time[hi + 1] <= level && joined(hi)) ++hi;
  if (static_cast<int>(hi - lo + 1) < options.min_picks) return std::nullopt;
  Detection d;
  d.candidate = c;
  d.fitted = false;
  d.flat = true;
  d.apex_trace = 0.5 * double(picks[lo].trace + picks[hi].trace);
  d.apex_time_ns = units::sToNs(
      quantile(std::vector<double>(time.begin() + long(lo), time.begin() + long(hi) + 1), 0.5));
  d.x_m = distanceAtTrace(b.x_m, d.apex_trace);
  if (options.velocity_m_per_ns) {
    d.velocity_m_per_ns = *options.velocity_m_per_ns;
    d.velocity_source = VelocitySource::kGiven;
    d.depth_m = depthFromApexTime(b, d.x_m, units::nsToS(d.apex_time_ns), d.velocity_m_per_ns);
  }
  d.picked_traces = static_cast<int>(hi - lo + 1);
  for (std::size_t i = lo; i <= hi; ++i)
    d.curve.push_back({double(picks[i].trace), d.apex_time_ns});
  return d;
}

}  // namespace

void PhysicalFitOptions::validate() const {
  if (velocity_m_per_ns)
    options::requireInRange("detect", "velocity_m_per_ns", *velocity_m_per_ns, 0.01, 0.3);
  options::requireInRange("detect", "min_relative_amplitude", min_relative_amplitude, 0.0, 1.0);
  options::requireInRange("detect", "min_picks", min_picks, 4, 100000);
  options::requireInRange("detect", "min_picks_each_side", min_picks_each_side, 0, 100000);
}

std::optional<Detection> fitDetection(const PreparedBscan& b, const Candidate& c,
                                      const PhysicalFitOptions& options) {
  const double period_s = 1.0 / b.frequency_hz;
  const auto& [left, candidate_apex, right] = c.keypoints;
  // The candidate's apex, moved to the strongest gained envelope within a few traces and a
  // period: keypoints regressed at coarse strides miss the apex by several traces.
  ImagePoint apex = candidate_apex;
  {
    const double half_traces = std::max(3.0, 0.15 * (c.box.trace_max - c.box.trace_min));
    const long t0 = std::max(0l, std::lround(candidate_apex.trace - half_traces));
    const long t1 =
        std::min(long(b.conditioned.traces()) - 1, std::lround(candidate_apex.trace + half_traces));
    const double dt = b.conditioned.dt_s();
    const long s0 =
        std::max(0l, std::lround((units::nsToS(candidate_apex.time_ns) - period_s) / dt));
    const long s1 = std::min(long(b.conditioned.samples()) - 1,
                             std::lround((units::nsToS(candidate_apex.time_ns) + period_s) / dt));
    float best = -1.0f;
    for (long t = t0; t <= t1; ++t)
      for (long s = s0; s <= s1; ++s) {
        const float v = b.envelopeAt(static_cast<std::size_t>(s), static_cast<std::size_t>(t)) *
                        b.row_gain[static_cast<std::size_t>(s)];
        if (v > best) {
          best = v;
          apex = {double(t), units::sToNs(double(s) * dt)};
        }
      }
  }
  // First guess: straight lines from the apex to either end keypoint.
  const auto keypoint_guess = [&](double trace) {
    const ImagePoint& end = trace < apex.trace ? left : right;
    const double span = end.trace - apex.trace;
    const double w = std::abs(span) > 1e-6 ? std::clamp((trace - apex.trace) / span, 0.0, 1.5) : 0;
    return units::nsToS(apex.time_ns + w * (end.time_ns - apex.time_ns));
  };
  HyperbolaFitOptions fit_options = geometryOf(b);
  fit_options.velocity_m_per_ns = options.velocity_m_per_ns;
  const double first = std::min(left.trace, c.box.trace_min);
  const double last = std::max(right.trace, c.box.trace_max);

  // Picks along the keypoints' guess, a fit, picks again along the fitted curve, a second fit.
  struct Fitted {
    HyperbolaFit fit;
    std::vector<Pick> picks;
  };
  const std::vector<Pick> first_picks =
      pickAlong(b, apex.trace, first, last, keypoint_guess, 0.6 * period_s, options);
  bool flatter_than_any_soil = false;  // a first fit ran to the fastest velocity
  const auto fitWith = [&](const HyperbolaFitOptions& fo) -> std::optional<Fitted> {
    Fitted f{{}, first_picks};
    for (int pass = 0; pass < 2; ++pass) {
      if (static_cast<int>(f.picks.size()) < options.min_picks) return std::nullopt;
      f.fit = fitHyperbola(fitPoints(b, f.picks), fo);
      if (pass == 0 && ranToFastestVelocity(f.fit)) flatter_than_any_soil = true;
      if (!plausible(f.fit)) return std::nullopt;
      if (pass == 0) {
        const auto fitted = [&](double trace) {
          return f.fit.timeAt(distanceAtTrace(b.x_m, trace), fo);
        };
        const double apex_trace = traceOfDistance(b.x_m, f.fit.x0_m);
        f.picks = pickAlong(b, apex_trace, first, last, fitted, 0.35 * period_s, options);
      }
    }
    return f;
  };
  std::optional<Fitted> chosen = fitWith(fit_options);
  if (!chosen && options.straight_air_gap_fallback && b.antenna_height_m > 0.0) {
    fit_options.air_gap = HyperbolaFitOptions::AirGap::kStraight;
    chosen = fitWith(fit_options);
  }
  if (!chosen) {
    if (!options.flat_reflections) return std::nullopt;
    // With a given velocity the fits above could not run to the fastest: a free one tells.
    if (options.velocity_m_per_ns && static_cast<int>(first_picks.size()) >= options.min_picks)
      flatter_than_any_soil =
          ranToFastestVelocity(fitHyperbola(fitPoints(b, first_picks), geometryOf(b)));
    return flatter_than_any_soil ? flatReflection(b, c, first_picks, options) : std::nullopt;
  }
  HyperbolaFit fit = chosen->fit;
  const std::vector<Pick>& picks = chosen->picks;
  const std::vector<HyperbolaPoint> points = fitPoints(b, picks);
  Detection d;
  d.candidate = c;
  HyperbolaFitOptions radius_options = fit_options;
  radius_options.fit_radius = true;
  if (static_cast<int>(points.size()) >= options.min_picks + 2) {
    const HyperbolaFit with_radius = fitHyperbola(points, radius_options);
    if (plausible(with_radius) && with_radius.radius_m > 0.0 &&
        with_radius.radius_m < with_radius.depth_m &&
        with_radius.radius_sigma_m < 0.5 * with_radius.radius_m) {
      fit = with_radius;
      d.radius_m = fit.radius_m;
    }
  }
  const double x_lo = std::min(b.x_m.front(), b.x_m.back());
  const double x_hi = std::max(b.x_m.front(), b.x_m.back());
  if (fit.x0_m < x_lo - b.trace_spacing_m || fit.x0_m > x_hi + b.trace_spacing_m)
    return std::nullopt;
  d.apex_trace = traceOfDistance(b.x_m, fit.x0_m);
  const auto before_apex = std::count_if(
      picks.begin(), picks.end(), [&](const Pick& p) { return double(p.trace) < d.apex_trace; });
  const auto after_apex = std::count_if(
      picks.begin(), picks.end(), [&](const Pick& p) { return double(p.trace) > d.apex_trace; });
  if (std::min(before_apex, after_apex) < options.min_picks_each_side) return std::nullopt;
  d.apex_time_ns = units::sToNs(fit.timeAt(fit.x0_m, d.radius_m ? radius_options : fit_options));
  d.x_m = fit.x0_m;
  d.depth_m = depthFromApexTime(b, d.x_m, units::nsToS(d.apex_time_ns), fit.velocity_m_per_ns);
  d.depth_sigma_m = fit.depth_sigma_m;
  d.velocity_m_per_ns = d.apparent_velocity_m_per_ns = fit.velocity_m_per_ns;
  d.velocity_sigma_m_per_ns = fit.velocity_sigma_m_per_ns;
  d.velocity_source = options.velocity_m_per_ns ? VelocitySource::kGiven : VelocitySource::kOwnFit;
  d.picked_traces = static_cast<int>(points.size());
  const auto [first_pick, last_pick] = std::minmax_element(
      picks.begin(), picks.end(), [](const Pick& a, const Pick& c) { return a.trace < c.trace; });
  const HyperbolaFitOptions& final_options = d.radius_m ? radius_options : fit_options;
  for (std::size_t t = first_pick->trace; t <= last_pick->trace; ++t)
    d.curve.push_back({double(t), units::sToNs(fit.timeAt(b.x_m[t], final_options))});
  return d;
}

double depthFromApexTime(const PreparedBscan& b, double x_m, double apex_time_s,
                         double velocity_m_per_ns) {
  const HyperbolaFitOptions o = geometryOf(b);
  HyperbolaFit f;
  f.x0_m = x_m;
  f.velocity_m_per_ns = velocity_m_per_ns;
  double lo = 0.0, hi = 50.0;
  for (int i = 0; i < 60; ++i) {
    f.depth_m = 0.5 * (lo + hi);
    (f.timeAt(x_m, o) > apex_time_s ? hi : lo) = f.depth_m;
  }
  return 0.5 * (lo + hi);
}

std::vector<double> velocityEvidence(const PreparedBscan& b,
                                     const std::vector<Detection>& detections,
                                     const LineVelocityOptions& options) {
  const double period_ns = units::sToNs(1.0 / b.frequency_hz);
  std::vector<double> v;
  for (const Detection& d : detections) {
    if (!d.fitted || d.picked_traces < options.min_picks ||
        d.velocity_sigma_m_per_ns > options.max_relative_sigma * d.apparent_velocity_m_per_ns)
      continue;
    double latest = d.apex_time_ns;
    for (const ImagePoint& p : d.curve) latest = std::max(latest, p.time_ns);
    if (latest - d.apex_time_ns >= options.min_moveout_periods * period_ns)
      v.push_back(d.apparent_velocity_m_per_ns);
  }
  return v;
}

std::optional<double> lineVelocity(const PreparedBscan& b, const std::vector<Detection>& detections,
                                   const LineVelocityOptions& options) {
  std::vector<double> v = velocityEvidence(b, detections, options);
  if (v.empty()) return std::nullopt;
  return quantile(std::move(v), options.quantile);
}

void applyLineVelocity(const PreparedBscan& b, double velocity_m_per_ns,
                       std::vector<Detection>& detections, VelocitySource source) {
  for (Detection& d : detections) {
    if (d.velocity_m_per_ns > 0) d.depth_sigma_m *= velocity_m_per_ns / d.velocity_m_per_ns;
    d.depth_m = depthFromApexTime(b, d.x_m, units::nsToS(d.apex_time_ns), velocity_m_per_ns);
    d.velocity_m_per_ns = velocity_m_per_ns;
    d.velocity_source = source;
  }
}

}  // namespace gprmap::detect
