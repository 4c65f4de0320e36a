// Scenes: parsing and the errors users make, materials at points, random scenes and determinism.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/geodesy.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/soil.h"
#include "gprmap/sim/survey.h"

namespace gprmap::sim {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

json baseScene() {
  return json::parse(R"({
    "extent": {"x_m": 2, "y_m": 1, "depth_m": 1},
    "soil": {"preset": "dry_sand"},
    "objects": [
      {"id": "p", "class": "pipe", "shape": "cylinder", "p1_m": [0.5, 0, -0.4], "p2_m": [0.5, 1, -0.4], "radius_m": 0.1,
       "material": "pvc", "hollow": {"wall_m": 0.01, "fill": "water"}},
      {"id": "s", "class": "stone", "shape": "sphere", "centre_m": [1.5, 0.5, -0.3], "radius_m": 0.05, "material": "stone"},
      {"id": "b", "class": "board", "shape": "box", "centre_m": [1.0, 0.5, -0.6], "size_m": [0.4, 0.2, 0.04],
       "yaw_deg": 90, "material": "wood"}
    ]
  })");
}

std::string errorOf(const json& doc) {
  try {
    Scene::fromJson(doc, "scene.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

/// What baseScene() holds at known points: air, the soil, the PVC pipe's wall and water, the
/// stone, the board turned by 90 degrees.
void expectBaseSceneMaterials(const Scene& s) {
  EXPECT_TRUE(s.materialAt({1.0, 0.5, 0.1}).air);
  const PointMaterial soil = s.materialAt({1.8, 0.1, -0.2});
  EXPECT_EQ(soil.object, -1);
  EXPECT_DOUBLE_EQ(soil.medium.eps_r, soilPreset("dry_sand").eps_r);
  const PointMaterial wall = s.materialAt({0.5, 0.5, -0.305});  // inside the 1 cm PVC wall
  EXPECT_EQ(wall.class_id, classId("pipe"));
  EXPECT_DOUBLE_EQ(wall.medium.eps_r, 3.0);
  EXPECT_DOUBLE_EQ(s.materialAt({0.5, 0.5, -0.4}).medium.eps_r, 80.0);  // water inside
  EXPECT_EQ(s.materialAt({1.5, 0.5, -0.3}).class_id, classId("stone"));
  // The board is turned by 90 degrees: 0.4 m along y now, 0.2 m along x.
  EXPECT_EQ(s.materialAt({1.0, 0.68, -0.6}).class_id, classId("board"));
  EXPECT_EQ(s.materialAt({1.15, 0.5, -0.6}).class_id, classId("soil"));
}

TEST(Scene, MaterialsAtPoints) {
  expectBaseSceneMaterials(Scene::fromJson(baseScene(), "scene.json"));
}

// The scene written and read again is the same scene: the same materials where the input put
// them (a field toJson dropped would move or remove one), and writing it again changes nothing.
TEST(Scene, RoundTripsThroughJson) {
  const Scene s = Scene::fromJson(baseScene(), "scene.json");
  const Scene back = Scene::fromJson(s.toJson(), "again.json");
  expectBaseSceneMaterials(back);
  EXPECT_EQ(back.toJson(), s.toJson());
}

TEST(Scene, ClearErrorsNamingTheField) {
  json outside = baseScene();
  outside["objects"][1]["centre_m"] = {1.98, 0.5, -0.3};
  EXPECT_THAT(errorOf(outside), HasSubstr("scene.json: /objects/1: object 's' reaches"));
  EXPECT_THAT(errorOf(outside), HasSubstr("outside the scene's extent"));
  json negative = baseScene();
  negative["objects"][1]["radius_m"] = -0.05;
  EXPECT_THAT(errorOf(negative), HasSubstr("/objects/1/radius_m: must be > 0, got -0.05"));
  json soil = baseScene();
  soil["soil"]["preset"] = "peat";
  EXPECT_THAT(errorOf(soil),
              HasSubstr("scene.json: /soil/preset: unknown soil 'peat' (known: dry_sand"));
  json cls = baseScene();
  cls["objects"][0]["class"] = "treasure";
  EXPECT_THAT(errorOf(cls), HasSubstr("/objects/0/class: unknown class 'treasure'"));
  json material = baseScene();
  material["objects"][2]["material"] = "gold";
  EXPECT_THAT(errorOf(material), HasSubstr("/objects/2/material: unknown material 'gold'"));
  json wall = baseScene();
  wall["objects"][0]["hollow"]["wall_m"] = 0.2;
  EXPECT_THAT(errorOf(wall),
              HasSubstr("/objects/0/hollow/wall_m: a wall of 0.2 m leaves no interior"));
  json missing = baseScene();
  missing["objects"][1].erase("radius_m");
  EXPECT_THAT(errorOf(missing), HasSubstr("/objects/1: required field 'radius_m' is missing"));
  const auto path = std::filesystem::temp_directory_path() / "gprmap_bad_scene.json";
  std::ofstream(path) << "{\"extent\": {";
  try {
    Scene::load(path);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("gprmap_bad_scene.json: malformed JSON"));
  }
  std::filesystem::remove(path);
}

TEST(Scene, HeterogeneousSoilVariesButKeepsItsMean) {
  json doc = baseScene();
  doc["soil"]["heterogeneity"] = {{"eps_r_std", 0.1}, {"seed", 4}};
  const Scene s = Scene::fromJson(doc, "scene.json");
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (double x = 0.01; x < 2.0; x += 0.037)
    for (double z = -0.99; z < -0.05; z += 0.041) {
      const PointMaterial m = s.materialAt({x, 0.97, z});
      if (m.object >= 0) continue;
      sum += m.medium.eps_r;
      sum2 += m.medium.eps_r * m.medium.eps_r;
      ++n;
    }
  const double mean = sum / n, std = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 3.0, 0.15);
  EXPECT_GT(std, 0.1);  // 10 % of eps_r 3 would be 0.3; a finite sample of a correlated field
  EXPECT_LT(std, 0.6);
}

TEST(Scene, RandomScenesAreReproducibleAndValid) {
  RandomSceneOptions o;
  o.seed = 42;
  o.min_objects = 3;
  o.max_objects = 8;
  const Scene a = randomScene(o), b = randomScene(o);
  EXPECT_EQ(a.toJson().dump(), b.toJson().dump());  // bit-identical
  o.seed = 43;
  EXPECT_NE(randomScene(o).toJson().dump(), a.toJson().dump());
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    o.seed = seed;
    const Scene s = randomScene(o);
    EXPECT_GE(s.objects.size(), 1u) << seed;
    EXPECT_NO_THROW(Scene::fromJson(s.toJson(), "random.json"))
        << seed;  // inside the extent, valid
  }
  o.soil = "wet_clay";
  EXPECT_EQ(randomScene(o).soil.preset, "wet_clay");
  o.soil = "mud";
  EXPECT_THROW(randomScene(o), ConfigError);
}

TEST(Scene, RandomSoilsDrawTheirHeterogeneityFromTheGivenRange) {
  RandomSceneOptions o;
  o.min_objects = 2;
  o.max_objects = 4;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    o.seed = seed;
    o.min_heterogeneity = 0.05;
    o.max_heterogeneity = 0.15;
    const Scene usual = randomScene(o);
    ASSERT_TRUE(usual.soil.heterogeneity.has_value());
    EXPECT_GE(usual.soil.heterogeneity->eps_r_std, 0.05);
    EXPECT_LE(usual.soil.heterogeneity->eps_r_std, 0.15);
    o.min_heterogeneity = o.max_heterogeneity = 0.0;
    const Scene homogeneous = randomScene(o);
    EXPECT_EQ(homogeneous.soil.heterogeneity->eps_r_std, 0.0) << seed;
    EXPECT_EQ(homogeneous.soil.heterogeneity->sigma_std, 0.0) << seed;
    for (const auto& layer : homogeneous.layers)
      EXPECT_EQ(layer.soil.heterogeneity->eps_r_std, 0.0) << seed;
    // Only the soils' variation differs: the same objects and the same soil preset.
    EXPECT_EQ(homogeneous.objects.size(), usual.objects.size()) << seed;
    EXPECT_EQ(homogeneous.soil.preset, usual.soil.preset) << seed;
    EXPECT_EQ(homogeneous.layers.size(), usual.layers.size()) << seed;
  }
  o.min_heterogeneity = 0.2;
  o.max_heterogeneity = 0.1;
  EXPECT_THROW(randomScene(o), ConfigError);
}

TEST(Scene, PlansExpandGridsAndRefuseLinesOutside) {
  const Scene s = Scene::fromJson(baseScene(), "scene.json");
  const SurveyPlan plan = SurveyPlan::fromJson(SurveyPlan::defaultPlanJson(s, 0.3), s, "plan.json");
  // Along x every 0.3 m across 1 m (0.2, 0.5, 0.8) and along y every 0.3 m across 2 m (0.2 .. 1.7).
  EXPECT_EQ(plan.lines.size(), 3u + 6u);
  json bad = SurveyPlan::defaultPlanJson(s);
  bad.erase("grid");
  bad["lines"] = json::array({json{{"start_m", {0.1, 0.5}}, {"end_m", {2.5, 0.5}}}});
  try {
    SurveyPlan::fromJson(bad, s, "plan.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(
        e.what(),
        HasSubstr("plan.json: /lines/0: line from (0.1, 0.5) to (2.5, 0.5) m leaves the scene"));
  }
}

TEST(Geodesy, EnuRoundTripAndKnownDistances) {
  const Geodetic origin{52.0, 4.37, 45.0};
  const Geodetic p = enuToGeodetic(origin, {100.0, 200.0, 3.0});
  const Eigen::Vector3d back = geodeticToEnu(origin, p);
  EXPECT_NEAR(back.x(), 100.0, 1e-6);
  EXPECT_NEAR(back.y(), 200.0, 1e-6);
  EXPECT_NEAR(back.z(), 3.0, 1e-6);
  // One degree of latitude at 52 N is 111.26 km along the meridian (WGS84).
  const Eigen::Vector3d north = geodeticToEnu({51.5, 0.0, 0.0}, {52.5, 0.0, 0.0});
  EXPECT_NEAR(north.y(), 111257.0, 150.0);
  EXPECT_NEAR(geodeticToEcef({0.0, 0.0, 0.0}).x(), 6378137.0, 1e-6);
}

}  // namespace
}  // namespace gprmap::sim
