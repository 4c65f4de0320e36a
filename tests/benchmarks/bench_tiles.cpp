// Mapping speed: observations fused per second into tiles (against OctoMap's own log-odds
// updates of the same points), query latency (against a scan of all cells), and Draco's encode
// rate and size (against zlib on the raw float32 records), and the 3D Tiles glTF encoding (exact
// geodesy per cell) against Draco's of the same tiles.

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <random>

#include "gprmap/core/classes.h"
#include "gprmap/export/draco_export.h"
#include "gprmap/export/tiles3d_export.h"
#include "gprmap/tiles/tile_store.h"

namespace {

using namespace gprmap;
namespace fs = std::filesystem;

tiles::StoreOptions delft() {
  tiles::StoreOptions o;
  o.crs = ProjectedCrs(31, true);
  return o;
}

/// A survey's worth of apex points: pipes every 2 m across a 50 x 50 m block (four tiles), a
/// point every 2 cm along each, with 1 cm of scatter.
std::vector<tiles::Observation> observations(std::size_t n) {
  const Eigen::Vector3d origin = ProjectedCrs(31, true).toProjected({52.0116, 4.3571, 44.5});
  std::mt19937 rng(7);
  std::normal_distribution<double> scatter(0.0, 0.01);
  std::vector<tiles::Observation> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double along = 0.02 * static_cast<double>(i % 2500);
    const double across = 2.0 * static_cast<double>((i / 2500) % 25);
    out[i].position_P =
        origin + Eigen::Vector3d(across + scatter(rng), along + scatter(rng), scatter(rng));
    out[i].class_id = classId("pipe");
    out[i].confidence = 0.8f;
    out[i].depth_m = 0.5f;
  }
  return out;
}

fs::path scratch(const char* tag) {
  const fs::path p = fs::temp_directory_path() /
                     (std::string("gprmap_bench_") + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

void BM_IngestIntoStore(benchmark::State& state) {
  const auto obs = observations(static_cast<std::size_t>(state.range(0)));
  const fs::path dir = scratch("ingest");
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir);
    tiles::TileStore store = tiles::TileStore::create(dir, delft());
    state.ResumeTiming();
    store.ingest("bench", "bench", obs);  // fusion, OpenVDB files, manifest
  }
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(obs.size()) * state.iterations(), benchmark::Counter::kIsRate);
  fs::remove_all(dir);
}
BENCHMARK(BM_IngestIntoStore)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

// Baseline: OctoMap's log-odds update of the same points in one tree, written as .bt.
void BM_OctomapUpdateBaseline(benchmark::State& state) {
  const auto obs = observations(static_cast<std::size_t>(state.range(0)));
  const Eigen::Vector3d origin = obs.front().position_P;
  const fs::path dir = scratch("octomap");
  fs::create_directories(dir);
  for (auto _ : state) {
    octomap::OcTree tree(0.02);
    for (const auto& o : obs) {
      const Eigen::Vector3d p = o.position_P - origin;
      tree.updateNode(octomap::point3d(float(p.x()), float(p.y()), float(p.z())), true, true);
    }
    tree.updateInnerOccupancy();
    tree.writeBinary((dir / "x.bt").string());
  }
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(obs.size()) * state.iterations(), benchmark::Counter::kIsRate);
  fs::remove_all(dir);
}
BENCHMARK(BM_OctomapUpdateBaseline)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

struct QueryFixture {
  fs::path dir = scratch("query");
  std::vector<tiles::Observation> obs = observations(100000);
  tiles::TileStore store;
  std::vector<tiles::Cell> all;
  QueryFixture() : store(tiles::TileStore::create(dir, delft())) {
    store.ingest("bench", "bench", obs);
    for (const auto& t : store.tiles()) {
      const auto c = store.cellsOfTile(t.key);
      all.insert(all.end(), c.begin(), c.end());
    }
  }
  ~QueryFixture() { fs::remove_all(dir); }
};

QueryFixture& queryFixture() {
  static QueryFixture f;
  return f;
}

void BM_QueryRadius(benchmark::State& state) {
  QueryFixture& f = queryFixture();
  std::size_t found = 0, k = 0;
  for (auto _ : state) {
    const auto cells = f.store.cellsInRadius(f.obs[(k++ * 7919) % f.obs.size()].position_P, 0.5);
    found += cells.size();
    benchmark::DoNotOptimize(cells.data());
  }
  state.counters["cells_in_store"] = static_cast<double>(f.all.size());
  state.counters["found_per_query"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_QueryRadius)->Unit(benchmark::kMicrosecond);

// Baseline: a scan of every fused cell of the store (what a flat point list would cost).
void BM_QueryScanBaseline(benchmark::State& state) {
  QueryFixture& f = queryFixture();
  std::size_t found = 0, k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d c = f.obs[(k++ * 7919) % f.obs.size()].position_P;
    std::vector<tiles::Cell> cells;
    for (const auto& cell : f.all)
      if ((cell.centre_P - c).norm() <= 0.5) cells.push_back(cell);
    found += cells.size();
    benchmark::DoNotOptimize(cells.data());
  }
  state.counters["found_per_query"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_QueryScanBaseline)->Unit(benchmark::kMicrosecond);

void BM_DracoEncode(benchmark::State& state) {
  QueryFixture& f = queryFixture();
  exporting::DracoOptions o;
  o.speed = static_cast<int>(state.range(0));
  std::size_t bytes = 0, points = 0;
  for (auto _ : state) {
    bytes = points = 0;
    for (const auto& t : f.store.tiles()) {
      const auto cells = f.store.cellsOfTile(t.key);
      const auto tile = exporting::encodeDracoTile(
          cells, t.key, f.store.options().tiling.origin(t.key), f.store.options(), o);
      bytes += tile.bytes.size();
      points += tile.points;
    }
  }
  const double raw = static_cast<double>(points) * (3 * 4 + 1 + 4 + 4);
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(points) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["ratio_vs_raw"] = raw / static_cast<double>(bytes);
  state.counters["bytes_per_point"] = static_cast<double>(bytes) / static_cast<double>(points);
}
BENCHMARK(BM_DracoEncode)->Arg(0)->Arg(3)->Arg(4)->Arg(5)->Arg(10)->Unit(benchmark::kMillisecond);

// The 3D Tiles content of the same tiles: every cell centre through UTM -> WGS84 -> ECEF -> the
// tile's east-north-up frame, then float32 glTF points. Compare with BM_DracoEncode/4.
void BM_GlbEncode(benchmark::State& state) {
  QueryFixture& f = queryFixture();
  std::size_t bytes = 0, points = 0;
  for (auto _ : state) {
    bytes = points = 0;
    for (const auto& t : f.store.tiles()) {
      const auto tile =
          exporting::encodeGlbTile(f.store.cellsOfTile(t.key), t.key, f.store.options());
      bytes += tile.bytes.size();
      points += tile.points;
    }
  }
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(points) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["bytes_per_point"] = static_cast<double>(bytes) / static_cast<double>(points);
}
BENCHMARK(BM_GlbEncode)->Unit(benchmark::kMillisecond);

// Baseline: zlib (level 6) on the same points as raw little-endian float32 xyz + uint8 class +
// float32 confidence + float32 depth.
void BM_ZlibRawBaseline(benchmark::State& state) {
  QueryFixture& f = queryFixture();
  std::string raw;
  for (const auto& t : f.store.tiles()) {
    const Eigen::Vector3d origin = f.store.options().tiling.origin(t.key);
    for (const auto& c : f.store.cellsOfTile(t.key)) {
      const Eigen::Vector3f p = (c.centre_P - origin).cast<float>();
      raw.append(reinterpret_cast<const char*>(p.data()), 12);
      raw.push_back(static_cast<char>(c.class_id));
      raw.append(reinterpret_cast<const char*>(&c.confidence), 4);
      raw.append(reinterpret_cast<const char*>(&c.depth_m), 4);
    }
  }
  std::vector<Bytef> out(compressBound(raw.size()));
  uLongf size = 0;
  for (auto _ : state) {
    size = out.size();
    compress2(out.data(), &size, reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 6);
  }
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(raw.size() / 21) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["ratio_vs_raw"] = static_cast<double>(raw.size()) / static_cast<double>(size);
}
BENCHMARK(BM_ZlibRawBaseline)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
