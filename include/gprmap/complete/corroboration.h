#pragma once
// Apexes that no other apex corroborates. A buried object wider than a survey's line spacing is
// seen on neighbouring lines or on the crossing ones; an apex alone is as often a false detection
// (clutter, a multiple) as a small stone, so completions keep to its immediate surroundings.

#include <Eigen/Core>
#include <vector>

namespace gprmap::complete {

/// An apex is uncorroborated when no other apex lies within this distance [m]: twice the widest
/// line spacing the completion data sets draw (0.3 m). 0.6 m, chosen on 40 training scenes of
/// seed 11 (models/gprnet.md): CD 2326 cm2 without the rule, 1103 with 0.4 m, 591 with 0.6 m,
/// 593 with 0.7 m, 617 with 0.8 m; F at 5 cm 0.531, 0.549, 0.559, 0.558, 0.553.
/// `gprmap run` uses twice its survey's line spacing where that is larger (run_survey.cpp).
inline constexpr double kCorroborationRadius_m = 0.6;

/// How far the completion of an uncorroborated apex reaches from it [m]: a stone's cap.
inline constexpr double kUncorroboratedExtent_m = 0.05;

/// For each point: true where no other point lies within `radius_m` (all false for radius 0).
/// Non-finite points are neither counted nor corroborated.
std::vector<bool> uncorroboratedPoints(const std::vector<Eigen::Vector3d>& points, double radius_m);

}  // namespace gprmap::complete
