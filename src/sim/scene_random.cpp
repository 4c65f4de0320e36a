// Random scenes for training and tests: reproducible from the seed alone (gprmap::Rng).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/options.h"
#include "gprmap/core/random.h"
#include "gprmap/core/units.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/soil.h"

namespace gprmap::sim {
namespace {

constexpr int kAttemptsPerObject = 60;
constexpr double kClearance_m = 0.05;  // between the bounds of two random objects

Soil randomSoil(Rng& rng, const std::string& preset_name, const RandomSceneOptions& options) {
  const auto& presets = soilPresets();
  const SoilPreset& p = preset_name.empty() ? presets[static_cast<std::size_t>(rng.integer(0, 5))]
                                            : soilPreset(preset_name);
  Soil s;
  s.preset = p.name;
  s.medium = {p.eps_r, p.sigma_S_per_m, false};
  Heterogeneity h;
  h.eps_r_std = rng.uniform(options.min_heterogeneity, options.max_heterogeneity);
  h.sigma_std = rng.uniform(2.0 * options.min_heterogeneity, 2.0 * options.max_heterogeneity);
  h.spectral_exponent = rng.uniform(2.5, 3.5);
  h.min_wavelength_m = 0.05;
  h.max_wavelength_m = rng.uniform(1.0, 3.0);
  h.seed = rng.next() >> 1;
  s.heterogeneity = h;
  return s;
}

/// A horizontal-ish segment through (cx, cy) at height z with direction `yaw`, clipped to the
/// extent inset by `inset`.
std::pair<Eigen::Vector3d, Eigen::Vector3d> crossingSegment(const Eigen::Vector3d& extent,
                                                            double cx, double cy, double z,
                                                            double yaw, double inset) {
  const Eigen::Vector2d d(std::cos(yaw), std::sin(yaw));
  double t_lo = -1e9, t_hi = 1e9;
  for (int a = 0; a < 2; ++a) {
    const double c = a == 0 ? cx : cy, lo = inset, hi = extent[a] - inset;
    if (std::fabs(d[a]) < 1e-9) continue;
    const double t1 = (lo - c) / d[a], t2 = (hi - c) / d[a];
    t_lo = std::max(t_lo, std::min(t1, t2));
    t_hi = std::min(t_hi, std::max(t1, t2));
  }
  return {{cx + t_lo * d.x(), cy + t_lo * d.y(), z}, {cx + t_hi * d.x(), cy + t_hi * d.y(), z}};
}

SceneObject randomObject(Rng& rng, const Eigen::Vector3d& extent, int index) {
  SceneObject o;
  const double u = rng.uniform();
  const double depth = extent.z();
  const double cx = rng.uniform(0.2 * extent.x(), 0.8 * extent.x());
  const double cy = rng.uniform(0.2 * extent.y(), 0.8 * extent.y());
  if (u < 0.3) {  // pipe
    o.class_id = classId("pipe");
    o.shape = SceneObject::Shape::kCylinder;
    o.radius_m = rng.uniform(0.03, 0.15);
    const double z = -rng.uniform(0.3 + o.radius_m, std::max(0.35 + o.radius_m, 0.7 * depth));
    std::tie(o.p1_m, o.p2_m) =
        crossingSegment(extent, cx, cy, z, rng.uniform(0.0, units::kPi), o.radius_m + 0.01);
    const int kind = rng.integer(0, 3);
    o.material_name = kind == 0 ? "steel" : kind == 3 ? "concrete" : "pvc";
    if (kind != 0) {
      o.wall_m = std::max(0.005, 0.1 * o.radius_m);
      o.fill = rng.uniform() < 0.5 ? "water" : "air";
    }
  } else if (u < 0.45) {  // cable
    o.class_id = classId("cable");
    o.shape = SceneObject::Shape::kCylinder;
    o.radius_m = rng.uniform(0.006, 0.02);
    const double z = -rng.uniform(0.2, std::max(0.25, 0.5 * depth));
    std::tie(o.p1_m, o.p2_m) =
        crossingSegment(extent, cx, cy, z, rng.uniform(0.0, units::kPi), o.radius_m + 0.01);
    o.material_name = "steel";
  } else if (u < 0.7) {  // stone
    o.class_id = classId("stone");
    o.shape = SceneObject::Shape::kSphere;
    o.radius_m = rng.uniform(0.03, 0.15);
    o.centre_m = {
        cx, cy,
        -rng.uniform(0.15 + o.radius_m, std::max(0.2 + o.radius_m, depth - o.radius_m - 0.1))};
    o.material_name = "stone";
  } else if (u < 0.85) {  // board
    o.class_id = classId("board");
    o.shape = SceneObject::Shape::kBox;
    o.size_m = {rng.uniform(0.3, 1.0), rng.uniform(0.2, 0.6), rng.uniform(0.02, 0.05)};
    o.yaw_deg = rng.uniform(0.0, 180.0);
    o.pitch_deg = rng.uniform(-10.0, 10.0);
    o.centre_m = {cx, cy, -rng.uniform(0.2, std::max(0.25, 0.7 * depth))};
    o.material_name = rng.uniform() < 0.6 ? "wood" : "concrete";
  } else {  // void
    o.class_id = classId("void");
    o.shape = SceneObject::Shape::kSphere;
    o.radius_m = rng.uniform(0.05, 0.2);
    o.centre_m = {
        cx, cy,
        -rng.uniform(0.2 + o.radius_m, std::max(0.25 + o.radius_m, depth - o.radius_m - 0.1))};
    o.material_name = rng.uniform() < 0.7 ? "air" : "water";
  }
  o.material = objectMaterial(o.material_name);
  o.id = fmt::format("{}{}", className(o.class_id), index);
  return o;
}

bool separated(const SceneObject& o, const std::vector<SceneObject>& others) {
  const auto [a, b] = o.bounds();
  for (const SceneObject& other : others) {
    const auto [c, d] = other.bounds();
    if ((a.array() < d.array() + kClearance_m).all() &&
        (c.array() < b.array() + kClearance_m).all())
      return false;
  }
  return true;
}

}  // namespace

void RandomSceneOptions::validate() const {
  options::requireInRange("scene random", "objects minimum", min_objects, 0, 200);
  options::requireInRange("scene random", "objects maximum", max_objects, min_objects, 200);
  options::requireInRange("scene random", "heterogeneity minimum", min_heterogeneity, 0.0, 0.5);
  options::requireInRange("scene random", "heterogeneity maximum", max_heterogeneity,
                          min_heterogeneity, 0.5);
  options::requireInRange("scene random", "extent x", extent_m.x(), 0.5, 1000.0);
  options::requireInRange("scene random", "extent y", extent_m.y(), 0.5, 1000.0);
  options::requireInRange("scene random", "extent depth", extent_m.z(), 0.5, 20.0);
  if (!soil.empty()) soilPreset(soil);
}

Scene randomScene(const RandomSceneOptions& options) {
  options.validate();
  Rng rng(options.seed);
  Scene s;
  s.name = fmt::format("random scene, seed {}", options.seed);
  s.extent_m = options.extent_m;
  s.soil = randomSoil(rng, options.soil, options);
  if (rng.uniform() < 0.4) {
    s.layers.push_back({rng.uniform(0.4, 0.8) * s.extent_m.z(), randomSoil(rng, "", options)});
  }
  if (rng.uniform() < 0.5) {
    s.ground.rough = true;
    s.ground.rms_height_m = rng.uniform(0.003, 0.015);
    s.ground.correlation_length_m = rng.uniform(0.2, 1.0);
    s.ground.seed = rng.next() >> 1;
  }
  const int count = rng.integer(options.min_objects, options.max_objects);
  const std::string what = s.name;
  for (int i = 0; i < count; ++i) {
    for (int attempt = 0; attempt < kAttemptsPerObject; ++attempt) {
      SceneObject o = randomObject(rng, s.extent_m, i);
      Scene trial = s;
      trial.objects = {o};
      bool ok = separated(o, s.objects);
      if (ok) {
        try {
          trial.validate(what);
        } catch (const ConfigError&) {
          ok = false;
        }
      }
      if (ok) {
        s.objects.push_back(std::move(o));
        break;
      }
    }
  }
  s.prepare();
  return s;
}

}  // namespace gprmap::sim
