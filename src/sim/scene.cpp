#include "gprmap/sim/scene.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/core/random.h"
#include "gprmap/core/units.h"
#include "gprmap/sim/soil.h"

namespace gprmap::sim {
namespace {

using nlohmann::json;
constexpr int kSoilModes = 96;     // random Fourier modes of a fractal soil field
constexpr int kSurfaceModes = 48;  // of a rough ground surface

Eigen::Vector3d vec3(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}
json toJsonVec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

Eigen::Matrix3d boxRotation(const SceneObject& o) {
  const double d = units::kPi / 180.0;
  return (Eigen::AngleAxisd(o.yaw_deg * d, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(o.pitch_deg * d, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(o.roll_deg * d, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// True when p lies in the cylinder of radius r around the segment [a, b], flat ends.
bool inCylinder(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                double r) {
  const Eigen::Vector3d ab = b - a;
  const double t = (p - a).dot(ab) / ab.squaredNorm();
  return t >= 0.0 && t <= 1.0 && (p - (a + t * ab)).norm() <= r;
}

bool insideShape(const SceneObject& o, const Eigen::Vector3d& p, double shrink) {
  switch (o.shape) {
    case SceneObject::Shape::kSphere:
      return (p - o.centre_m).norm() <= o.radius_m - shrink;
    case SceneObject::Shape::kCylinder:
      return inCylinder(p, o.p1_m, o.p2_m, o.radius_m - shrink);
    case SceneObject::Shape::kBox: {
      const Eigen::Vector3d local = boxRotation(o).transpose() * (p - o.centre_m);
      return (local.cwiseAbs().array() <= (0.5 * o.size_m.array() - shrink)).all();
    }
  }
  return false;
}

Soil soilFromJson(const json& j, const std::string& where) {
  Soil s;
  if (j.contains("preset")) {
    s.preset = j.at("preset");
    try {
      const SoilPreset& p = soilPreset(s.preset);
      s.medium = {p.eps_r, p.sigma_S_per_m, false};
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("{}/preset: {}", where, e.what()));
    }
  } else if (j.contains("eps_r") && j.contains("sigma_S_per_m")) {
    s.medium = {j.at("eps_r").get<double>(), j.at("sigma_S_per_m").get<double>(), false};
  } else {
    throw ConfigError(fmt::format("{}: give a preset or both eps_r and sigma_S_per_m", where));
  }
  if (j.contains("eps_r") && j.contains("preset")) s.medium.eps_r = j.at("eps_r");
  if (j.contains("sigma_S_per_m") && j.contains("preset"))
    s.medium.sigma_S_per_m = j.at("sigma_S_per_m");
  if (j.contains("heterogeneity")) {
    const json& h = j.at("heterogeneity");
    Heterogeneity het;
    het.eps_r_std = h.value("eps_r_std", het.eps_r_std);
    het.sigma_std = h.value("sigma_std", het.sigma_std);
    het.spectral_exponent = h.value("spectral_exponent", het.spectral_exponent);
    het.min_wavelength_m = h.value("min_wavelength_m", het.min_wavelength_m);
    het.max_wavelength_m = h.value("max_wavelength_m", het.max_wavelength_m);
    het.seed = h.value("seed", het.seed);
    if (!(het.max_wavelength_m > het.min_wavelength_m)) {
      throw ConfigError(
          fmt::format("{}/heterogeneity: max_wavelength_m must exceed min_wavelength_m", where));
    }
    s.heterogeneity = het;
  }
  return s;
}

json soilToJson(const Soil& s) {
  json j;
  if (!s.preset.empty()) {
    j["preset"] = s.preset;
  } else {
    j["eps_r"] = s.medium.eps_r;
    j["sigma_S_per_m"] = s.medium.sigma_S_per_m;
  }
  if (s.heterogeneity) {
    const Heterogeneity& h = *s.heterogeneity;
    j["heterogeneity"] = {{"eps_r_std", h.eps_r_std},
                          {"sigma_std", h.sigma_std},
                          {"spectral_exponent", h.spectral_exponent},
                          {"min_wavelength_m", h.min_wavelength_m},
                          {"max_wavelength_m", h.max_wavelength_m},
                          {"seed", h.seed}};
  }
  return j;
}

}  // namespace

Medium objectMaterial(const std::string& name) {
  struct Named {
    const char* name;
    Medium medium;
  };
  static const Named kMaterials[] = {
      {"pec", {1.0, 0.0, true}},        {"steel", {1.0, 0.0, true}},
      {"iron", {1.0, 0.0, true}},       {"pvc", {3.0, 0.0, false}},
      {"concrete", {6.5, 0.01, false}}, {"wood", {2.0, 0.0005, false}},
      {"stone", {6.0, 0.001, false}},   {"water", {80.0, 0.05, false}},
      {"air", {1.0, 0.0, false}},
  };
  std::string known;
  for (const Named& m : kMaterials) {
    if (name == m.name) return m.medium;
    known += (known.empty() ? "" : ", ") + std::string(m.name);
  }
  throw ConfigError(fmt::format(
      "unknown material '{}' (known: {}, or give eps_r and sigma_S_per_m)", name, known));
}

bool SceneObject::contains(const Eigen::Vector3d& p) const { return insideShape(*this, p, 0.0); }

bool SceneObject::inInterior(const Eigen::Vector3d& p) const {
  return wall_m.has_value() && insideShape(*this, p, *wall_m);
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> SceneObject::bounds() const {
  switch (shape) {
    case Shape::kSphere:
      return {centre_m.array() - radius_m, centre_m.array() + radius_m};
    case Shape::kCylinder: {  // the end discs reach r sqrt(1 - a_i^2) along axis i
      const Eigen::Vector3d a = (p2_m - p1_m).normalized();
      const Eigen::Vector3d reach =
          radius_m * (Eigen::Vector3d::Ones() - a.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
      return {p1_m.cwiseMin(p2_m) - reach, p1_m.cwiseMax(p2_m) + reach};
    }
    case Shape::kBox: {
      const Eigen::Vector3d half = (boxRotation(*this).cwiseAbs() * size_m) * 0.5;
      return {centre_m - half, centre_m + half};
    }
  }
  return {centre_m, centre_m};
}

double Scene::Field::evaluate(const Eigen::Vector3d& p) const {
  double v = 0.0;
  for (const Mode& m : modes) v += m.amplitude * std::cos(m.k.dot(p) + m.phase);
  return v;
}

Scene::Field Scene::makeField(const Heterogeneity& h) {
  // Random Fourier modes with |k| log-uniform between the wavelength bounds and amplitudes of a
  // power-law spectrum P(k) ~ k^-beta in 3D (weight P(k) k^3 per log-uniform draw), normalized
  // to unit variance.
  Rng rng(h.seed);
  Field f;
  const double k_lo = 2.0 * units::kPi / h.max_wavelength_m,
               k_hi = 2.0 * units::kPi / h.min_wavelength_m;
  double variance = 0.0;
  for (int i = 0; i < kSoilModes; ++i) {
    const double k = k_lo * std::pow(k_hi / k_lo, rng.uniform());
    const double cos_theta = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * units::kPi);
    const double sin_theta = std::sqrt(1.0 - cos_theta * cos_theta);
    const Eigen::Vector3d dir(sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta);
    const double a = std::sqrt(std::pow(k, 3.0 - h.spectral_exponent));
    f.modes.push_back({k * dir, a, rng.uniform(0.0, 2.0 * units::kPi)});
    variance += 0.5 * a * a;
  }
  for (Mode& m : f.modes) m.amplitude /= std::sqrt(variance);
  return f;
}

Scene::Field Scene::makeSurface(const Ground& g) {
  // Gaussian-correlated surface: wavenumbers drawn from the Gaussian spectrum of the correlation
  // length, equal amplitudes scaled to the rms height.
  Field f;
  if (!g.rough || g.rms_height_m <= 0.0) return f;
  Rng rng(g.seed);
  for (int i = 0; i < kSurfaceModes; ++i) {
    const Eigen::Vector3d k(rng.normal() * std::sqrt(2.0) / g.correlation_length_m,
                            rng.normal() * std::sqrt(2.0) / g.correlation_length_m, 0.0);
    f.modes.push_back(
        {k, g.rms_height_m * std::sqrt(2.0 / kSurfaceModes), rng.uniform(0.0, 2.0 * units::kPi)});
  }
  return f;
}

void Scene::prepare() {
  std::sort(layers.begin(), layers.end(),
            [](const SoilLayer& a, const SoilLayer& b) { return a.top_depth_m < b.top_depth_m; });
  soil_fields_.clear();
  soil_fields_.push_back(soil.heterogeneity ? makeField(*soil.heterogeneity) : Field{});
  for (const SoilLayer& l : layers)
    soil_fields_.push_back(l.soil.heterogeneity ? makeField(*l.soil.heterogeneity) : Field{});
  surface_ = makeSurface(ground);
}

double Scene::groundHeight_m(double x, double y) const { return surface_.evaluate({x, y, 0.0}); }

Medium Scene::soilAt(const Soil& s, const Field* field, const Eigen::Vector3d& p) const {
  Medium m = s.medium;
  if (s.heterogeneity && field && !field->modes.empty()) {
    const double g = field->evaluate(p);
    m.eps_r = std::max(1.0, m.eps_r * (1.0 + s.heterogeneity->eps_r_std * g));
    m.sigma_S_per_m = std::max(0.0, m.sigma_S_per_m * (1.0 + s.heterogeneity->sigma_std * g));
  }
  return m;
}

PointMaterial Scene::materialAt(const Eigen::Vector3d& p) const {
  PointMaterial out;
  for (int i = static_cast<int>(objects.size()) - 1; i >= 0; --i) {
    const SceneObject& o = objects[static_cast<std::size_t>(i)];
    if (!o.contains(p)) continue;
    out.object = i;
    out.class_id = o.class_id;
    out.medium = o.inInterior(p) ? objectMaterial(o.fill) : o.material;
    return out;
  }
  const double surface = groundHeight_m(p.x(), p.y());
  if (p.z() > surface) {
    out.air = true;
    return out;
  }
  const double depth = surface - p.z();
  std::size_t which = 0;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    if (depth >= layers[l].top_depth_m) which = l + 1;
  }
  const Soil& s = which == 0 ? soil : layers[which - 1].soil;
  out.medium = soilAt(s, soil_fields_.empty() ? nullptr : &soil_fields_[which], p);
  return out;
}

void Scene::validate(const std::string& what) const {
  const Eigen::Vector3d lo(0.0, 0.0, -extent_m.z()), hi(extent_m.x(), extent_m.y(), 0.0);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const SceneObject& o = objects[i];
    const std::string where = fmt::format("{}: /objects/{}", what, i);
    const auto [a, b] = o.bounds();
    if ((a.array() < lo.array() - 1e-9).any() || (b.array() > hi.array() + 1e-9).any()) {
      throw ConfigError(
          fmt::format("{}: object '{}' reaches ({:.3g}, {:.3g}, {:.3g}) to ({:.3g}, {:.3g}, "
                      "{:.3g}) m, outside the scene's extent (0..{:g}, 0..{:g}, -{:g}..0)",
                      where, o.id, a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), extent_m.x(),
                      extent_m.y(), extent_m.z()));
    }
    if (o.shape == SceneObject::Shape::kCylinder && (o.p2_m - o.p1_m).norm() < 1e-9) {
      throw ConfigError(fmt::format("{}/p2_m: the cylinder's axis has zero length", where));
    }
    if (o.shape == SceneObject::Shape::kBox && (o.size_m.array() <= 0.0).any()) {
      throw ConfigError(fmt::format("{}/size_m: box sizes must be > 0", where));
    }
    if (o.wall_m) {
      const double limit =
          o.shape == SceneObject::Shape::kBox ? 0.5 * o.size_m.minCoeff() : o.radius_m;
      if (*o.wall_m >= limit) {
        throw ConfigError(
            fmt::format("{}/hollow/wall_m: a wall of {} m leaves no interior", where, *o.wall_m));
      }
    }
  }
  for (std::size_t l = 0; l < layers.size(); ++l) {
    if (layers[l].top_depth_m >= extent_m.z()) {
      throw ConfigError(
          fmt::format("{}: /layers/{}/top_depth_m: {} m is below the scene's depth of {} m", what,
                      l, layers[l].top_depth_m, extent_m.z()));
    }
  }
}

Scene Scene::fromJson(const json& doc, const std::string& what) {
  validateJson(doc, embeddedSchema("scene.schema.json"), what);
  Scene s;
  s.name = doc.value("name", "");
  const json& e = doc.at("extent");
  s.extent_m = Eigen::Vector3d(e.at("x_m").get<double>(), e.at("y_m").get<double>(),
                               e.at("depth_m").get<double>());
  if (doc.contains("ground")) {
    const json& g = doc.at("ground");
    s.ground.rough = g.at("type") == "rough";
    s.ground.rms_height_m = g.value("rms_height_m", s.ground.rough ? 0.01 : 0.0);
    s.ground.correlation_length_m = g.value("correlation_length_m", s.ground.correlation_length_m);
    s.ground.seed = g.value("seed", s.ground.seed);
  }
  s.soil = soilFromJson(doc.at("soil"), what + ": /soil");
  if (doc.contains("layers")) {
    for (std::size_t l = 0; l < doc.at("layers").size(); ++l) {
      const json& j = doc.at("layers")[l];
      s.layers.push_back({j.at("top_depth_m").get<double>(),
                          soilFromJson(j.at("soil"), fmt::format("{}: /layers/{}/soil", what, l))});
    }
  }
  const json& objects = doc.at("objects");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const json& j = objects[i];
    const std::string where = fmt::format("{}: /objects/{}", what, i);
    SceneObject o;
    o.id = j.value("id", fmt::format("object{}", i));
    try {
      o.class_id = classId(j.at("class").get<std::string>());
    } catch (const ConfigError& err) {
      throw ConfigError(fmt::format("{}/class: {}", where, err.what()));
    }
    const std::string shape = j.at("shape");
    o.shape = shape == "sphere" ? SceneObject::Shape::kSphere
              : shape == "box"  ? SceneObject::Shape::kBox
                                : SceneObject::Shape::kCylinder;
    if (j.at("material").is_string()) {
      o.material_name = j.at("material");
      try {
        o.material = objectMaterial(o.material_name);
      } catch (const ConfigError& err) {
        throw ConfigError(fmt::format("{}/material: {}", where, err.what()));
      }
    } else {
      o.material = {j.at("material").at("eps_r").get<double>(),
                    j.at("material").at("sigma_S_per_m").get<double>(), false};
    }
    if (j.contains("centre_m")) o.centre_m = vec3(j.at("centre_m"));
    if (j.contains("size_m")) o.size_m = vec3(j.at("size_m"));
    o.yaw_deg = j.value("yaw_deg", 0.0);
    o.pitch_deg = j.value("pitch_deg", 0.0);
    o.roll_deg = j.value("roll_deg", 0.0);
    if (j.contains("p1_m")) o.p1_m = vec3(j.at("p1_m"));
    if (j.contains("p2_m")) o.p2_m = vec3(j.at("p2_m"));
    o.radius_m = j.value("radius_m", 0.0);
    if (j.contains("hollow")) {
      o.wall_m = j.at("hollow").at("wall_m").get<double>();
      o.fill = j.at("hollow").value("fill", "air");
    }
    s.objects.push_back(std::move(o));
  }
  s.validate(what);
  s.prepare();
  return s;
}

json Scene::toJson() const {
  json doc;
  if (!name.empty()) doc["name"] = name;
  doc["extent"] = {{"x_m", extent_m.x()}, {"y_m", extent_m.y()}, {"depth_m", extent_m.z()}};
  doc["ground"] = ground.rough ? json{{"type", "rough"},
                                      {"rms_height_m", ground.rms_height_m},
                                      {"correlation_length_m", ground.correlation_length_m},
                                      {"seed", ground.seed}}
                               : json{{"type", "flat"}};
  doc["soil"] = soilToJson(soil);
  if (!layers.empty()) {
    doc["layers"] = json::array();
    for (const SoilLayer& l : layers)
      doc["layers"].push_back({{"top_depth_m", l.top_depth_m}, {"soil", soilToJson(l.soil)}});
  }
  doc["objects"] = json::array();
  for (const SceneObject& o : objects) {
    json j = {{"id", o.id}, {"class", className(o.class_id)}};
    j["material"] = o.material_name.empty() ? json{{"eps_r", o.material.eps_r},
                                                   {"sigma_S_per_m", o.material.sigma_S_per_m}}
                                            : json(o.material_name);
    switch (o.shape) {
      case SceneObject::Shape::kSphere:
        j["shape"] = "sphere";
        j["centre_m"] = toJsonVec(o.centre_m);
        j["radius_m"] = o.radius_m;
        break;
      case SceneObject::Shape::kBox:
        j["shape"] = "box";
        j["centre_m"] = toJsonVec(o.centre_m);
        j["size_m"] = toJsonVec(o.size_m);
        j["yaw_deg"] = o.yaw_deg;
        j["pitch_deg"] = o.pitch_deg;
        j["roll_deg"] = o.roll_deg;
        break;
      case SceneObject::Shape::kCylinder:
        j["shape"] = "cylinder";
        j["p1_m"] = toJsonVec(o.p1_m);
        j["p2_m"] = toJsonVec(o.p2_m);
        j["radius_m"] = o.radius_m;
        break;
    }
    if (o.wall_m) j["hollow"] = {{"wall_m", *o.wall_m}, {"fill", o.fill}};
    doc["objects"].push_back(j);
  }
  return doc;
}

Scene Scene::load(const std::filesystem::path& path) {
  return fromJson(readValidatedJson(path.string(), "scene.schema.json"), path.string());
}

void Scene::save(const std::filesystem::path& path) const {
  writeFileAtomically(path, toJson().dump(2) + "\n");
}

}  // namespace gprmap::sim
