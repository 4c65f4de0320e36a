#pragma once
/// \file
/// From a candidate (box and keypoints) to a physical detection: the reflection's time is picked
/// on the envelope at every trace near the candidate's curve, and hyperbola_fit.h's model is
/// fitted to the picks (twice: the second pass re-picks around the first fit's curve). The radius
/// is kept where it is resolvable (a fit with r converges to 0 < r < depth with sigma below r / 2);
/// otherwise the point-diffractor fit (r = 0) stands.

#include <optional>
#include <vector>

#include "gprmap/detect/bscan_prep.h"
#include "gprmap/detect/detection.h"

namespace gprmap::detect {

struct PhysicalFitOptions {
  std::optional<double> velocity_m_per_ns;  ///< given: only x0, depth (and r) are fitted
  double min_relative_amplitude = 0.15;     ///< picks weaker than this times the apex's are dropped
  int min_picks = 5;
  /// Picks needed on either side of the fitted apex: with fewer, the apex is extrapolated from
  /// one flank, its position traded against the velocity (a flank near the line's end, or one
  /// lost in clutter), and the fit is refused (the detector keeps a confident candidate unfitted
  /// at its own apex: detector.h, unfitted_min_score). 4, chosen on training scenes 0-11 and the
  /// seed-111 scenes (models/parnet.md, "One-sided fits"). 0: every fit stands.
  int min_picks_each_side = 4;
  /// With antennas above the ground, a reflection the refracted-ray model cannot fit is fitted
  /// again with the straight-ray one (hyperbola_fit.h, AirGap). The refracted model fails on
  /// high-permittivity soils and low frequencies, where the air gap is a small fraction of a
  /// wavelength and the antenna is coupled into the ground (gprMax's clay reference, 400 MHz);
  /// where it fits, it stays: it is the better on the training scenes' depths (models/parnet.md).
  bool straight_air_gap_fallback = true;
  /// A reflection flatter than any soil's hyperbola (the point fit runs to the fastest velocity,
  /// 0.3 m/ns) is a flat reflector's top, such as a board's: it is kept, unfitted, its apex the
  /// middle of the picks within a tenth of a period of the earliest, its depth from the line's
  /// velocity. Off: such a reflection is dropped.
  bool flat_reflections = true;
  void validate() const;
};

/// The line's velocity from its detections' own fits: the `quantile` of the apparent velocities
/// of well-determined fits. A pipe crossed at an angle theta draws a hyperbola of apparent
/// velocity v / sin(theta), never slower than the soil, so a low quantile, not the mean, is the
/// soil's; point-like objects (stones) give v itself.
struct LineVelocityOptions {
  double quantile = 0.25;
  int min_picks = 9;
  double max_relative_sigma = 0.15;
  /// The fitted curve must fall this many periods below its apex over the picks: a flat
  /// reflection (a board's top) carries no velocity. Half a period, chosen on training scenes
  /// 0-11 and the seed-111 scenes (models/parnet.md): a whole period left out most shallow and
  /// short-flanked fits, so a scene's few deep ones set its velocity.
  double min_moveout_periods = 0.5;
};
std::optional<double> lineVelocity(const PreparedBscan& bscan,
                                   const std::vector<Detection>& detections,
                                   const LineVelocityOptions& options = {});
/// The apparent velocities of the well-determined fits that `lineVelocity` takes its quantile of.
std::vector<double> velocityEvidence(const PreparedBscan& bscan,
                                     const std::vector<Detection>& detections,
                                     const LineVelocityOptions& options = {});

/// Depth of the top (below the ground) that an apex time implies at a velocity, on the fit's
/// geometry (offset, antenna height, time zero).
double depthFromApexTime(const PreparedBscan& bscan, double x_m, double apex_time_s,
                         double velocity_m_per_ns);

/// Gives every detection the line's (or the survey's: `source`) velocity and the depth its apex
/// time implies at it; its own fit stays in apparent_velocity_m_per_ns.
void applyLineVelocity(const PreparedBscan& bscan, double velocity_m_per_ns,
                       std::vector<Detection>& detections,
                       VelocitySource source = VelocitySource::kLine);

/// nullopt when the reflection cannot be picked on enough traces or the fit fails or lands
/// outside the data (no velocity in (0.01, 0.3) m/ns, apex outside the line) or rests on one flank
/// (PhysicalFitOptions::min_picks_each_side), except a flat
/// reflection (PhysicalFitOptions::flat_reflections): unfitted, with no depth unless a velocity
/// is given (HyperbolaDetector::fitCandidates gives it the line's).
std::optional<Detection> fitDetection(const PreparedBscan& bscan, const Candidate& candidate,
                                      const PhysicalFitOptions& options);

}  // namespace gprmap::detect
