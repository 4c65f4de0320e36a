// GIS export's object extraction (export/mapped_objects.h): cells linked into objects and drawn
// as lines, against PCL's Euclidean clustering of the same cell centres at the same distance
// (k-d tree, one class at a time), the well-known way of finding connected point groups.

#include <benchmark/benchmark.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/extract_clusters.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <random>

#include "gprmap/core/classes.h"
#include "gprmap/export/mapped_objects.h"
#include "gprmap/tiles/tile_store.h"

namespace {

using namespace gprmap;
namespace fs = std::filesystem;

/// A completed survey's worth of utilities: `pipes` parallel pipes 1 m apart, 20 m long, each a
/// tube of 8 cm radius in 2 cm cells (about 3 400 cells a pipe), across two tiles.
struct Store {
  fs::path dir;
  std::optional<tiles::TileStore> store;
  std::vector<tiles::Cell> cells;
  explicit Store(int pipes)
      : dir(fs::temp_directory_path() /
            ("gprmap_bench_objects_" + std::to_string(::getpid()) + "_" + std::to_string(pipes))) {
    fs::remove_all(dir);
    tiles::StoreOptions o;
    o.crs = ProjectedCrs(31, true);
    store.emplace(tiles::TileStore::create(dir, o));
    const Eigen::Vector3d origin = o.crs.toProjected({52.0116, 4.3571, 44.5});
    std::vector<tiles::Observation> obs;
    for (int p = 0; p < pipes; ++p)
      for (double along = 0.0; along <= 20.0; along += 0.02)
        for (double a = -0.08; a <= 0.081; a += 0.02)
          for (double b = -0.08; b <= 0.081; b += 0.02) {
            if (a * a + b * b > 0.0065) continue;
            tiles::Observation ob;
            ob.position_P = origin + Eigen::Vector3d(along, 1.0 * p + a, b);
            ob.class_id = classId(p % 3 == 2 ? "cable" : "pipe");
            ob.depth_m = static_cast<float>(0.6 - b);
            obs.push_back(ob);
          }
    store->ingest("bench", "bench", obs);
    for (const auto& t : store->tiles()) {
      const auto c = store->cellsOfTile(t.key);  // also warms the store's caches
      cells.insert(cells.end(), c.begin(), c.end());
    }
  }
  ~Store() { fs::remove_all(dir); }
};

Store& storeWith(int pipes) {
  static std::map<int, std::unique_ptr<Store>> stores;
  auto& s = stores[pipes];
  if (!s) s = std::make_unique<Store>(pipes);
  return *s;
}

void BM_MappedObjects(benchmark::State& state) {
  Store& s = storeWith(static_cast<int>(state.range(0)));
  std::size_t objects = 0;
  for (auto _ : state) {
    const auto found = exporting::mappedObjects(*s.store);
    objects = found.size();
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["cells"] = static_cast<double>(s.cells.size());
  state.counters["objects"] = static_cast<double>(objects);
  state.counters["cells_per_s"] = benchmark::Counter(
      static_cast<double>(s.cells.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MappedObjects)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);

// Baseline: PCL's Euclidean clustering of the same cells, per class, at the same 0.1 m.
void BM_PclEuclideanClustersBaseline(benchmark::State& state) {
  Store& s = storeWith(static_cast<int>(state.range(0)));
  std::size_t objects = 0;
  for (auto _ : state) {
    objects = 0;
    std::map<int, pcl::PointCloud<pcl::PointXYZ>::Ptr> by_class;
    const Eigen::Vector3d origin = s.cells.front().centre_P;
    for (const tiles::Cell& c : s.cells) {
      auto& cloud = by_class[c.class_id];
      if (!cloud) cloud.reset(new pcl::PointCloud<pcl::PointXYZ>);
      const Eigen::Vector3f p = (c.centre_P - origin).cast<float>();
      cloud->push_back({p.x(), p.y(), p.z()});
    }
    for (const auto& [cls, cloud] : by_class) {
      pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
      tree->setInputCloud(cloud);
      std::vector<pcl::PointIndices> clusters;
      pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
      ec.setClusterTolerance(0.1);
      ec.setMinClusterSize(1);
      ec.setMaxClusterSize(std::numeric_limits<int>::max());
      ec.setSearchMethod(tree);
      ec.setInputCloud(cloud);
      ec.extract(clusters);
      objects += clusters.size();
    }
  }
  state.counters["cells"] = static_cast<double>(s.cells.size());
  state.counters["objects"] = static_cast<double>(objects);
  state.counters["cells_per_s"] = benchmark::Counter(
      static_cast<double>(s.cells.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PclEuclideanClustersBaseline)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
