#pragma once
/// \file
/// Underground scenes (`scene.json`, schema `schemas/scene.schema.json`): an extent, a ground
/// surface (flat or rough), soil with optional layers and a seeded fractal heterogeneity, and
/// objects (spheres, oriented boxes, cylinders given by an axis segment) with a class and a
/// material, optionally hollow with a fill.
///
/// Scene frame: x and y horizontal, z up, the mean ground surface at z = 0, metres. The scene
/// covers 0 <= x <= extent.x_m, 0 <= y <= extent.y_m, -extent.depth_m <= z. Later objects are
/// drawn over earlier ones.

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace gprmap::sim {

/// Electrical properties of a medium.
struct Medium {
  double eps_r = 1.0;
  double sigma_S_per_m = 0.0;
  bool pec = false;  ///< perfect conductor (metal)
};

/// A named object material ("pec", "steel", "pvc", "concrete", "wood", "stone", "water", "air") or
/// explicit values. Throws ConfigError for an unknown name.
Medium objectMaterial(const std::string& name);

/// Seeded fractal perturbation of the soil: a random field with a power-law spectrum
/// (exponent `spectral_exponent`, 3 for a Brownian-like soil, between wavelengths min and max),
/// unit variance, scaling eps_r by (1 + eps_r_std g) and sigma by (1 + sigma_std g) so that
/// wetter spots are both slower and lossier, as in Peplinski's mixing model.
struct Heterogeneity {
  double eps_r_std = 0.1;  ///< relative standard deviation of eps_r
  double sigma_std = 0.2;  ///< relative standard deviation of sigma
  double spectral_exponent = 3.0;
  double min_wavelength_m = 0.05;
  double max_wavelength_m = 2.0;
  std::uint64_t seed = 1;
};

struct Soil {
  std::string preset;  ///< one of soilPresets(); empty when eps_r/sigma are given
  Medium medium;       ///< the resolved values
  std::optional<Heterogeneity> heterogeneity;
};

/// A soil layer below a depth (measured down from the ground surface) [m].
struct SoilLayer {
  double top_depth_m = 0.0;
  Soil soil;
};

struct Ground {
  bool rough = false;
  double rms_height_m = 0.0;          ///< rough only
  double correlation_length_m = 0.5;  ///< rough only
  std::uint64_t seed = 1;
};

struct SceneObject {
  enum class Shape { kSphere, kBox, kCylinder };
  std::string id;
  int class_id = 0;
  Shape shape = Shape::kSphere;
  std::string material_name;  ///< as given ("pvc"), or empty for explicit values
  Medium material;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();     ///< sphere, box
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();       ///< box: full lengths along its axes
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;  ///< box orientation (z, y, x)
  Eigen::Vector3d p1_m = Eigen::Vector3d::Zero(), p2_m = Eigen::Vector3d::Zero();  ///< cylinder
  double radius_m = 0.0;  ///< sphere, cylinder
  /// Hollow objects: wall thickness and the fill inside ("air" or "water").
  std::optional<double> wall_m;
  std::string fill = "air";

  /// Signed distance-like test: true when `p` lies inside the object's outer surface.
  bool contains(const Eigen::Vector3d& p) const;
  /// True when `p` lies inside the hollow interior (always false for solid objects).
  bool inInterior(const Eigen::Vector3d& p) const;
  /// Axis-aligned bounds of the outer surface.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds() const;
};

/// What a point of the scene is made of.
struct PointMaterial {
  Medium medium;
  int class_id = 0;  ///< 0 (soil) in soil and air
  int object = -1;   ///< index into Scene::objects, -1 for soil and air
  bool air = false;  ///< above the ground surface
};

class Scene {
 public:
  std::string name;
  Eigen::Vector3d extent_m = Eigen::Vector3d(1, 1, 1);  ///< x, y, depth
  Ground ground;
  Soil soil;
  std::vector<SoilLayer> layers;  ///< sorted by depth
  std::vector<SceneObject> objects;

  /// Height of the ground surface at (x, y) [m] (0 when flat).
  double groundHeight_m(double x, double y) const;
  /// Material at a scene point; thread safe.
  PointMaterial materialAt(const Eigen::Vector3d& p) const;
  /// Throws ConfigError naming the field for objects outside the extent and other impossible
  /// values; `what` names the scene in messages.
  void validate(const std::string& what) const;

  /// Builds the random fields (call after changing soil, layers or ground); done by fromJson.
  void prepare();

  static Scene fromJson(const nlohmann::json& doc, const std::string& what);
  nlohmann::json toJson() const;
  /// Reads, validates (schema and geometry) and prepares a scene file.
  static Scene load(const std::filesystem::path& path);
  /// Writes the scene atomically.
  void save(const std::filesystem::path& path) const;

 private:
  struct Mode {
    Eigen::Vector3d k;
    double amplitude, phase;
  };
  struct Field {
    std::vector<Mode> modes;
    double evaluate(const Eigen::Vector3d& p) const;
  };
  static Field makeField(const Heterogeneity& h);
  static Field makeSurface(const Ground& g);
  Medium soilAt(const Soil& soil, const Field* field, const Eigen::Vector3d& p) const;

  std::vector<Field> soil_fields_;  ///< one per soil (index 0: top soil, then layers)
  Field surface_;
};

/// Options of `gprmap scene random`.
struct RandomSceneOptions {
  std::uint64_t seed = 1;
  std::string soil;  ///< empty: drawn from the presets
  int min_objects = 2, max_objects = 6;
  /// The soils' permittivity heterogeneity (the standard deviation of eps_r as a fraction of it)
  /// is drawn uniformly from [min, max]; the conductivity's from twice that range.
  double min_heterogeneity = 0.05, max_heterogeneity = 0.15;
  Eigen::Vector3d extent_m = Eigen::Vector3d(4.0, 4.0, 1.5);
  void validate() const;
};

/// A reproducible random scene: soil (heterogeneous, sometimes layered), a rough or flat
/// ground, and pipes, cables, stones, boards and voids of random sizes, depths and orientations.
Scene randomScene(const RandomSceneOptions& options);

}  // namespace gprmap::sim
