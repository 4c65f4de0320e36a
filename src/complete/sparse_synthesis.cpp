#include "gprmap/complete/sparse_synthesis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/core/options.h"
#include "gprmap/core/staged_folder.h"
#include "gprmap/core/units.h"
#include "gprmap/core/version.h"
#include "gprmap/sim/ground_truth.h"

namespace gprmap::complete {
namespace {

constexpr double kSampleStep_m = 0.01;  // along a line, when looking for an object's top
constexpr double kScanStep_m = 0.005;   // down a vertical, before bisection
constexpr double kEdgeInset_m = 0.2;    // survey lines stay this far inside the scene
constexpr double kLineEnd_m = 0.02;     // apexes closer to a line's end are not seen

struct Line {
  Eigen::Vector2d start, direction;
  double length = 0.0;
};

/// Lines at `spacing` perpendicular to `normal`, clipped to the scene inset by kEdgeInset_m.
std::vector<Line> parallelLines(const Eigen::Vector3d& extent, double angle, double spacing) {
  const Eigen::Vector2d u(std::cos(angle), std::sin(angle)), n(-u.y(), u.x());
  const Eigen::Vector2d lo(kEdgeInset_m, kEdgeInset_m),
      hi(extent.x() - kEdgeInset_m, extent.y() - kEdgeInset_m);
  double n_min = 1e9, n_max = -1e9;
  for (double x : {lo.x(), hi.x()}) {
    for (double y : {lo.y(), hi.y()}) {
      n_min = std::min(n_min, n.dot(Eigen::Vector2d(x, y)));
      n_max = std::max(n_max, n.dot(Eigen::Vector2d(x, y)));
    }
  }
  std::vector<Line> lines;
  for (double c = n_min + 0.5 * spacing; c < n_max; c += spacing) {
    const Eigen::Vector2d base = c * n;
    double t_lo = -1e9, t_hi = 1e9;
    for (int a = 0; a < 2; ++a) {
      if (std::fabs(u[a]) < 1e-12) {
        if (base[a] < lo[a] || base[a] > hi[a]) t_lo = 1e9;
        continue;
      }
      const double t1 = (lo[a] - base[a]) / u[a], t2 = (hi[a] - base[a]) / u[a];
      t_lo = std::max(t_lo, std::min(t1, t2));
      t_hi = std::min(t_hi, std::max(t1, t2));
    }
    if (t_hi - t_lo > 0.2) lines.push_back({base + t_lo * u, u, t_hi - t_lo});
  }
  return lines;
}

/// Highest z of the object on the vertical through (x, y), if it meets it.
std::optional<double> topAt(const sim::SceneObject& o, double x, double y, double z_lo,
                            double z_hi) {
  double z = z_hi;
  while (z >= z_lo && !o.contains({x, y, z})) z -= kScanStep_m;
  if (z < z_lo) return std::nullopt;
  double inside = z, outside = std::min(z + kScanStep_m, z_hi + kScanStep_m);
  for (int i = 0; i < 14; ++i) {
    const double mid = 0.5 * (inside + outside);
    (o.contains({x, y, mid}) ? inside : outside) = mid;
  }
  return inside;
}

/// The apex of the object's cut by a line's vertical plane: the line parameter and height of the
/// cut's highest point.
std::optional<std::pair<double, double>> apexOnLine(const sim::SceneObject& o, const Line& line) {
  const auto [bmin, bmax] = o.bounds();
  // The part of the line inside the object's horizontal bounds.
  double t_lo = 0.0, t_hi = line.length;
  for (int a = 0; a < 2; ++a) {
    const double s = line.start[a], d = line.direction[a];
    if (std::fabs(d) < 1e-12) {
      if (s < bmin[a] || s > bmax[a]) return std::nullopt;
      continue;
    }
    const double t1 = (bmin[a] - s) / d, t2 = (bmax[a] - s) / d;
    t_lo = std::max(t_lo, std::min(t1, t2));
    t_hi = std::min(t_hi, std::max(t1, t2));
  }
  if (t_hi < t_lo) return std::nullopt;
  std::optional<std::pair<double, double>> best;
  for (double t = t_lo; t <= t_hi + 1e-9; t += kSampleStep_m) {
    const Eigen::Vector2d p = line.start + t * line.direction;
    const auto top = topAt(o, p.x(), p.y(), bmin.z(), bmax.z());
    if (top && (!best || *top > best->second)) best = std::make_pair(t, *top);
  }
  if (!best) return best;
  // Refine between the neighbouring samples (the cut's top is unimodal for convex objects).
  auto height = [&](double t) {
    const Eigen::Vector2d p = line.start + t * line.direction;
    return topAt(o, p.x(), p.y(), bmin.z(), bmax.z()).value_or(-1e9);
  };
  double lo = std::max(t_lo, best->first - kSampleStep_m),
         hi = std::min(t_hi, best->first + kSampleStep_m);
  for (int i = 0; i < 30; ++i) {
    const double a = lo + (hi - lo) / 3.0, b = hi - (hi - lo) / 3.0;
    (height(a) < height(b) ? lo : hi) = height(a) < height(b) ? a : b;
  }
  const double t = 0.5 * (lo + hi), z = height(t);
  if (z > best->second) best = std::make_pair(t, z);
  return best;
}

/// Angle between a line and a cylinder's horizontal axis [deg]; 90 for other shapes.
double crossingAngle_deg(const sim::SceneObject& o, const Line& line) {
  if (o.shape != sim::SceneObject::Shape::kCylinder) return 90.0;
  Eigen::Vector2d axis = (o.p2_m - o.p1_m).head<2>();
  if (axis.norm() < 1e-9) return 90.0;
  const double c = std::fabs(axis.normalized().dot(line.direction));
  return std::acos(std::min(1.0, c)) * 180.0 / units::kPi;
}

int poisson(Rng& rng, double mean) {
  const double limit = std::exp(-mean);
  int k = 0;
  for (double p = rng.uniform(); p > limit; p *= rng.uniform()) ++k;
  return k;
}

}  // namespace

void SparseSynthesisOptions::validate() const {
  const char* owner = "sparse synthesis";
  options::requireInRange(owner, "line spacing minimum", line_spacing_min_m, 0.02, 5.0);
  options::requireInRange(owner, "line spacing maximum", line_spacing_max_m, line_spacing_min_m,
                          5.0);
  options::requireInRange(owner, "detection probability", detection_probability, 0.0, 1.0);
  options::requireInRange(owner, "minimum crossing angle", min_crossing_angle_deg, 0.0, 90.0);
  options::requireInRange(owner, "along-line sigma", along_sigma_m, 0.0, 1.0);
  options::requireInRange(owner, "depth sigma", depth_sigma_m, 0.0, 1.0);
  options::requireInRange(owner, "depth scale sigma", depth_scale_sigma, 0.0, 0.5);
  options::requireInRange(owner, "false detections per m2", false_detections_per_m2, 0.0, 100.0);
}

void CompletionExampleOptions::validate() const {
  sparse.validate();
  sim::RandomSceneOptions scene;
  scene.min_objects = min_objects;
  scene.max_objects = max_objects;
  scene.extent_m = extent_m;
  scene.soil = soil;
  scene.validate();
}

std::vector<io::LabelledPoint> synthesizeSparseApexes(const sim::Scene& scene,
                                                      const SparseSynthesisOptions& options,
                                                      Rng& rng) {
  options.validate();
  const double spacing = rng.uniform(options.line_spacing_min_m, options.line_spacing_max_m);
  const double angle = rng.uniform(0.0, 0.5 * units::kPi);
  std::vector<Line> lines = parallelLines(scene.extent_m, angle, spacing);
  const std::vector<Line> across = parallelLines(scene.extent_m, angle + 0.5 * units::kPi, spacing);
  lines.insert(lines.end(), across.begin(), across.end());

  std::vector<io::LabelledPoint> points;
  auto place = [&](const Line& line, double t, double depth, std::uint8_t class_id, int instance) {
    const Eigen::Vector2d p = line.start + std::clamp(t, 0.0, line.length) * line.direction;
    const double z = scene.groundHeight_m(p.x(), p.y()) - depth;
    points.push_back({Eigen::Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                      static_cast<float>(z)),
                      class_id, 1.0f, instance});
  };
  for (const Line& line : lines) {
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
      const sim::SceneObject& o = scene.objects[k];
      const auto apex = apexOnLine(o, line);
      // An apex at the very end of a line is no apex: the hyperbola's top lies beyond it.
      if (!apex || apex->first < kLineEnd_m || apex->first > line.length - kLineEnd_m) continue;
      // Every draw happens whether or not the crossing is kept, so that one option's change does
      // not reshuffle the rest of the scene.
      const bool detected = rng.uniform() < options.detection_probability;
      const double dt = options.along_sigma_m * rng.normal();
      const double scale = 1.0 + options.depth_scale_sigma * rng.normal();
      const double dz = options.depth_sigma_m * rng.normal();
      if (!detected || crossingAngle_deg(o, line) < options.min_crossing_angle_deg) continue;
      const Eigen::Vector2d p = line.start + apex->first * line.direction;
      const double depth = scene.groundHeight_m(p.x(), p.y()) - apex->second;
      place(line, apex->first + dt, std::max(0.0, depth * scale + dz),
            static_cast<std::uint8_t>(o.class_id), static_cast<int>(k));
    }
  }
  const double area =
      (scene.extent_m.x() - 2 * kEdgeInset_m) * (scene.extent_m.y() - 2 * kEdgeInset_m);
  const int false_count = lines.empty() ? 0 : poisson(rng, options.false_detections_per_m2 * area);
  for (int i = 0; i < false_count; ++i) {
    const Line& line =
        lines[static_cast<std::size_t>(rng.integer(0, static_cast<int>(lines.size()) - 1))];
    place(line, rng.uniform(0.0, line.length), rng.uniform(0.1, 0.9 * scene.extent_m.z()), 0, -1);
  }
  return points;
}

CompletionExample makeCompletionExample(std::uint64_t seed,
                                        const CompletionExampleOptions& options) {
  options.validate();
  sim::RandomSceneOptions so;
  so.seed = seed;
  so.soil = options.soil;
  so.min_objects = options.min_objects;
  so.max_objects = options.max_objects;
  so.extent_m = options.extent_m;
  CompletionExample e;
  e.name = fmt::format("seed {}", seed);
  e.scene = sim::randomScene(so);
  Rng rng(seed ^ 0x5ca1ab1e0ddba11ULL);
  e.sparse = synthesizeSparseApexes(e.scene, options.sparse, rng);
  e.dense = sim::objectSurfacePoints(e.scene, kDenseSpacing_m);
  return e;
}

void writeCompletionDataset(const std::filesystem::path& target, std::uint64_t seed, int count,
                            const CompletionExampleOptions& options) {
  options::requireInRange("dataset completion", "examples", count, 1, 100000);
  options.validate();
  StagedFolder staged(target, "completion_set.json");  // appears whole when done
  const std::filesystem::path& folder = staged.path();
  nlohmann::json index = {
      {"writer", fmt::format("gprmap {}", versionString())},
      {"seed", seed},
      {"options",
       {{"objects", {options.min_objects, options.max_objects}},
        {"extent_m", {options.extent_m.x(), options.extent_m.y(), options.extent_m.z()}},
        {"line_spacing_m", {options.sparse.line_spacing_min_m, options.sparse.line_spacing_max_m}},
        {"detection_probability", options.sparse.detection_probability},
        {"depth_scale_sigma", options.sparse.depth_scale_sigma},
        {"false_detections_per_m2", options.sparse.false_detections_per_m2}}},
      {"examples", nlohmann::json::array()}};
  for (int i = 0; i < count; ++i) {
    const std::uint64_t example_seed = seed * 1000 + static_cast<std::uint64_t>(i);
    const CompletionExample e = makeCompletionExample(example_seed, options);
    const std::string name = fmt::format("scene_{:04d}", i);
    const std::filesystem::path dir = folder / name;
    std::filesystem::create_directories(dir);
    e.scene.save(dir / "scene.json");
    io::writePly(e.sparse, dir / "sparse.ply", "scene frame (x, y horizontal, z up), metres");
    io::writePly(e.dense, dir / "dense.ply", "scene frame (x, y horizontal, z up), metres");
    index["examples"].push_back({{"folder", name},
                                 {"seed", example_seed},
                                 {"objects", e.scene.objects.size()},
                                 {"soil", e.scene.soil.preset},
                                 {"sparse_points", e.sparse.size()},
                                 {"dense_points", e.dense.size()}});
  }
  writeFileAtomically(folder / "completion_set.json", index.dump(2) + "\n");
  staged.commit();
}

namespace {
CompletionExample readExample(const std::filesystem::path& dir, const std::string& name) {
  CompletionExample e;
  e.name = name;
  e.scene = sim::Scene::load(dir / "scene.json");
  e.sparse = io::readPly(dir / "sparse.ply");
  e.dense = io::readPly(dir / "dense.ply");
  return e;
}
}  // namespace

std::vector<CompletionExample> readCompletionDataset(const std::filesystem::path& folder) {
  if (std::filesystem::exists(folder / "completion_set.json")) {
    const nlohmann::json index =
        readValidatedJson((folder / "completion_set.json").string(), "completion_set.schema.json");
    std::vector<CompletionExample> out;
    for (const auto& item : index["examples"]) {
      const std::string name = item["folder"].get<std::string>();
      out.push_back(readExample(folder / name, name));
    }
    return out;
  }
  if (std::filesystem::exists(folder / "scene.json"))
    return {readExample(folder, folder.filename().string())};
  throw IoError(
      fmt::format("{}: neither a completion data set (completion_set.json) nor an "
                  "example folder (scene.json, sparse.ply, dense.ply)",
                  folder.string()));
}

std::vector<CompletionExample> readCompletionDatasets(
    const std::vector<std::filesystem::path>& folders) {
  if (folders.size() == 1) return readCompletionDataset(folders.front());
  std::vector<CompletionExample> out;
  std::set<std::string> names;
  for (const std::filesystem::path& folder : folders) {
    const std::filesystem::path normal = folder.lexically_normal();
    const std::string set_name =
        (normal.has_filename() ? normal : normal.parent_path()).filename().string();
    for (CompletionExample& e : readCompletionDataset(folder)) {
      e.name = set_name + "/" + e.name;
      if (!names.insert(e.name).second)
        throw ConfigError(
            fmt::format("{}: example {} is already in another data set", folder.string(), e.name));
      out.push_back(std::move(e));
    }
  }
  return out;
}

}  // namespace gprmap::complete
