// Localization speed against store size: a sequence query (8 traces) and a single A-scan query
// against tile stores of 10 k, 100 k and 1 M descriptor records (256 floats each, a record every
// 5 cm along lines 0.5 m apart: 40 per square metre), with a 2 m prior radius. Warm: the tiles
// near the prior already read; cold: the store opened afresh, so the query reads its tiles.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "gprmap/core/random.h"
#include "gprmap/localize/localizer.h"
#include "gprmap/tiles/tile_store.h"

namespace {

using namespace gprmap;
namespace fs = std::filesystem;
constexpr int kDim = 256;
constexpr double kSpacing_m = 0.05, kLineSpacing_m = 0.5;

std::vector<float> randomUnit(Rng& rng) {
  std::vector<float> v(kDim);
  double n = 0;
  for (float& x : v) {
    x = static_cast<float>(rng.normal());
    n += double(x) * x;
  }
  for (float& x : v) x = static_cast<float>(x / std::sqrt(n));
  return v;
}

struct StoreOfSize {
  fs::path dir;
  Eigen::Vector3d origin;
  int traces_per_line = 0;
  explicit StoreOfSize(int records) {
    dir = fs::temp_directory_path() /
          ("gprmap_bench_localize_" + std::to_string(records) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    tiles::StoreOptions o;
    o.crs = ProjectedCrs(31, true);
    origin = o.crs.toProjected({52.0116, 4.3571, 45.0});
    tiles::TileStore store = tiles::TileStore::create(dir, o);
    store.ingest("bench", "bench", {});
    // A square area: lines of equal length side by side.
    const double side = std::sqrt(records / (1.0 / kSpacing_m / kLineSpacing_m));
    traces_per_line = static_cast<int>(side / kSpacing_m);
    Rng rng(11);
    std::vector<tiles::DescriptorRecord> all;
    all.reserve(static_cast<std::size_t>(records));
    for (int i = 0; i < records; ++i) {
      tiles::DescriptorRecord r;
      r.line = i / traces_per_line;
      r.trace = i % traces_per_line;
      r.position_P = origin + Eigen::Vector3d(r.trace * kSpacing_m, r.line * kLineSpacing_m, 0.0);
      r.vector = randomUnit(rng);
      all.push_back(std::move(r));
    }
    store.putDescriptors("bench", all, "bench/1");
  }
  ~StoreOfSize() { fs::remove_all(dir); }
};

StoreOfSize& storeOf(int records) {
  static std::map<int, std::unique_ptr<StoreOfSize>> stores;
  auto& s = stores[records];
  if (!s) s = std::make_unique<StoreOfSize>(records);
  return *s;
}

localize::LocalizeQuery queryNearTheMiddle(const tiles::TileStore& store, const StoreOfSize& s,
                                           int traces) {
  const Eigen::Vector3d centre =
      s.origin + Eigen::Vector3d(0.5 * s.traces_per_line * kSpacing_m,
                                 0.25 * s.traces_per_line * kSpacing_m, 0.0);
  const auto near = store.descriptorsNear(centre, 0.1);
  localize::LocalizeQuery q;
  for (int k = 0; k < traces && k < static_cast<int>(near.size()); ++k)
    q.descriptors.push_back(near[static_cast<std::size_t>(k)].vector);
  q.spacing_m = kSpacing_m;
  q.prior_P = centre;
  q.radius_m = 2.0;
  return q;
}

void BM_LocalizeWarm(benchmark::State& state) {
  StoreOfSize& s = storeOf(static_cast<int>(state.range(0)));
  const tiles::TileStore store = tiles::TileStore::open(s.dir);
  const int traces = static_cast<int>(state.range(1));
  const localize::LocalizeQuery q = queryNearTheMiddle(store, s, traces);
  localize::LocalizeOptions o;
  o.method =
      traces > 1 ? localize::LocalizeMethod::kSequence : localize::LocalizeMethod::kCorrelation;
  std::size_t searched = 0;
  for (auto _ : state) searched = localize::localizeInStore(store, q, o).searched;
  state.counters["records_in_store"] = static_cast<double>(state.range(0));
  state.counters["records_searched"] = static_cast<double>(searched);
}
BENCHMARK(BM_LocalizeWarm)
    ->Args({10000, 1})
    ->Args({100000, 1})
    ->Args({1000000, 1})
    ->Args({10000, 8})
    ->Args({100000, 8})
    ->Args({1000000, 8})
    ->Unit(benchmark::kMillisecond);

void BM_LocalizeCold(benchmark::State& state) {
  StoreOfSize& s = storeOf(static_cast<int>(state.range(0)));
  localize::LocalizeQuery q;
  {
    const tiles::TileStore store = tiles::TileStore::open(s.dir);
    q = queryNearTheMiddle(store, s, 8);
  }
  for (auto _ : state) {
    const tiles::TileStore store = tiles::TileStore::open(s.dir);
    benchmark::DoNotOptimize(localize::localizeInStore(store, q, {}).score);
  }
  state.counters["records_in_store"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_LocalizeCold)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// Baseline: the single A-scan matched against every record of the store (no prior, no tiles).
void BM_BruteForceBaseline(benchmark::State& state) {
  StoreOfSize& s = storeOf(static_cast<int>(state.range(0)));
  const tiles::TileStore store = tiles::TileStore::open(s.dir);
  const std::vector<tiles::DescriptorRecord> all = store.descriptorsNear(s.origin, 1e9);
  localize::LocalizeQuery q = queryNearTheMiddle(store, s, 1);
  q.radius_m = 1e9;
  localize::LocalizeOptions o;
  o.method = localize::LocalizeMethod::kCorrelation;
  for (auto _ : state) benchmark::DoNotOptimize(localize::localize(all, q, o).score);
  state.counters["records_searched"] = static_cast<double>(all.size());
}
BENCHMARK(BM_BruteForceBaseline)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
