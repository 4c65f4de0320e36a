// Localization speed against store size: a sequence query (8 traces) and a single A-scan query
// against tile stores of 10 k, 100 k and 1 M descriptor records (256 floats each, a record every
// 5 cm along lines 0.5 m apart: 40 per square metre), with a 2 m prior radius, and with a 20 m
// prior (a GNSS-denied start: about 50 000 records) searched exactly or through the tiles' FAISS
// indexes. Warm: the tiles near the prior already read (and indexed) by the same localizer;
// cold: the store opened afresh, so the query reads its tiles. And the one-time cost of
// whitening a tile's learned descriptors, and what describing a query costs before its search.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "gprmap/core/random.h"
#include "gprmap/localize/descriptor_index.h"
#include "gprmap/localize/descriptor_whitening.h"
#include "gprmap/localize/localizer.h"
#include "gprmap/localize/scan_describer.h"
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
  StoreOfSize(int records, const std::string& kind) {
    dir = fs::temp_directory_path() /
          ("gprmap_bench_localize_" + std::to_string(records) + "_" +
           kind.substr(0, kind.find('/')) + "_" + std::to_string(::getpid()));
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
    store.putDescriptors("bench", all, kind);
  }
  ~StoreOfSize() { fs::remove_all(dir); }
};

// Records of a non-learned kind unless `kind` says otherwise ("netvlad/..." are whitened).
StoreOfSize& storeOf(int records, const std::string& kind = "bench/1") {
  static std::map<std::pair<int, std::string>, std::unique_ptr<StoreOfSize>> stores;
  auto& s = stores[{records, kind}];
  if (!s) s = std::make_unique<StoreOfSize>(records, kind);
  return *s;
}

localize::LocalizeQuery queryNearTheMiddle(const tiles::TileStore& store, const StoreOfSize& s,
                                           int traces, double radius_m = 2.0) {
  const Eigen::Vector3d centre =
      s.origin + Eigen::Vector3d(0.5 * s.traces_per_line * kSpacing_m,
                                 0.25 * s.traces_per_line * kSpacing_m, 0.0);
  const auto near = store.descriptorsNear(centre, 0.1);
  localize::LocalizeQuery q;
  for (int k = 0; k < traces && k < static_cast<int>(near.size()); ++k)
    q.descriptors.push_back(near[static_cast<std::size_t>(k)].vector);
  q.spacing_m = kSpacing_m;
  q.prior_P = centre;
  q.radius_m = radius_m;
  return q;
}

// Args: records in the store, query traces, prior radius (m), search (0 exact, 1 FAISS index).
void BM_LocalizeWarm(benchmark::State& state) {
  StoreOfSize& s = storeOf(static_cast<int>(state.range(0)));
  const tiles::TileStore store = tiles::TileStore::open(s.dir);
  const int traces = static_cast<int>(state.range(1));
  const localize::LocalizeQuery q =
      queryNearTheMiddle(store, s, traces, static_cast<double>(state.range(2)));
  localize::LocalizeOptions o;
  o.method =
      traces > 1 ? localize::LocalizeMethod::kSequence : localize::LocalizeMethod::kCorrelation;
  o.search =
      state.range(3) ? localize::DescriptorSearch::kIndex : localize::DescriptorSearch::kExact;
  localize::StoreLocalizer localizer(store);
  localize::LocalizeResult r = localizer.locate(q, o);  // reads (and indexes) the tiles
  for (auto _ : state) r = localizer.locate(q, o);
  state.counters["records_in_store"] = static_cast<double>(state.range(0));
  state.counters["records_searched"] = static_cast<double>(r.searched);
  state.counters["scored"] = static_cast<double>(r.scored);
}
BENCHMARK(BM_LocalizeWarm)
    ->Args({10000, 1, 2, 0})
    ->Args({100000, 1, 2, 0})
    ->Args({1000000, 1, 2, 0})
    ->Args({10000, 8, 2, 0})
    ->Args({100000, 8, 2, 0})
    ->Args({1000000, 8, 2, 0})
    ->Args({1000000, 1, 20, 0})
    ->Args({1000000, 1, 20, 1})
    ->Args({1000000, 8, 20, 0})
    ->Args({1000000, 8, 20, 1})
    ->Unit(benchmark::kMillisecond);

// The vectors of one full tile of the million-record store (`store` keeps them).
std::vector<const std::vector<float>*> fullTileVectors(const tiles::TileStore& store,
                                                       const StoreOfSize& s) {
  std::vector<const std::vector<float>*> vectors;
  for (const auto& r : store.descriptorsOfTile(
           store.tilesNear(s.origin + Eigen::Vector3d(30.0, 30.0, 0.0), 0.1).front()))
    vectors.push_back(&r.vector);
  return vectors;
}

// Building one full tile's index (25.6 m, 26 000 records): what the first indexed query of a
// tile costs on top of reading it.
void BM_IndexOneTile(benchmark::State& state) {
  StoreOfSize& s = storeOf(1000000);
  const tiles::TileStore store = tiles::TileStore::open(s.dir);
  const auto vectors = fullTileVectors(store, s);
  for (auto _ : state) benchmark::DoNotOptimize(localize::DescriptorIndex(vectors, kDim).size());
  state.counters["records"] = static_cast<double>(vectors.size());
}
BENCHMARK(BM_IndexOneTile)->Unit(benchmark::kMillisecond)->Iterations(3);

// The same warm queries against a million records of a learned kind (NetVLAD's): matched
// whitened with the statistics of the tiles near the prior, lag 0, as `eval localize` does.
// Args: query traces, prior radius (m).
void BM_LocalizeWarmLearned(benchmark::State& state) {
  StoreOfSize& s = storeOf(1000000, "netvlad/bench");
  const tiles::TileStore store = tiles::TileStore::open(s.dir);
  const int traces = static_cast<int>(state.range(0));
  localize::LocalizeQuery q =
      queryNearTheMiddle(store, s, traces, static_cast<double>(state.range(1)));
  q.kind = "netvlad/bench";
  localize::LocalizeOptions o;
  o.method =
      traces > 1 ? localize::LocalizeMethod::kSequence : localize::LocalizeMethod::kCorrelation;
  o.max_lag = 0;
  localize::StoreLocalizer localizer(store);
  localize::LocalizeResult r = localizer.locate(q, o);  // reads and whitens the tiles
  for (auto _ : state) r = localizer.locate(q, o);
  state.counters["records_searched"] = static_cast<double>(r.searched);
}
BENCHMARK(BM_LocalizeWarmLearned)->Args({1, 2})->Args({8, 2})->Unit(benchmark::kMillisecond);

// Describing a query, the other half of its cost: NetVLAD (the shipped weights, one libtorch
// thread) and the correlation descriptor, of traces of 512 samples over 25.6 ns at 400 MHz, as
// `gprmap localize` describes them: a single A-scan with NetVLAD's time search (three
// descriptions), a sequence of 8 without. Args: family (0 NetVLAD, 1 correlation), traces.
void BM_DescribeQuery(benchmark::State& state) {
  const auto family = state.range(0) == 0 ? localize::DescriptorFamily::kNetVlad
                                          : localize::DescriptorFamily::kCorrelation;
  const auto traces = static_cast<std::size_t>(state.range(1));
  Radargram rg(512, traces, 0.05e-9);
  rg.antenna().frequency_hz = 400e6;
  Rng rng(4);
  for (float& v : rg.data()) v = static_cast<float>(rng.normal());
  const localize::ScanDescriber describer(family);
  const double time_search_ns = traces == 1 ? localize::kDefaultNetVladTimeSearch_ns : 0.0;
  for (auto _ : state)
    benchmark::DoNotOptimize(describer.query(rg, 0, traces, 1e-9, time_search_ns, "bench"));
}
BENCHMARK(BM_DescribeQuery)
    ->Args({0, 1})
    ->Args({0, 8})
    ->Args({1, 1})
    ->Args({1, 8})
    ->Unit(benchmark::kMillisecond);

// Whitening one full tile's records (NetVLAD's descriptors, localizer.h): the statistics and a
// whitened copy of every record, what the first query of a learned kind pays per tile set.
void BM_WhitenOneTile(benchmark::State& state) {
  StoreOfSize& s = storeOf(1000000);
  const tiles::TileStore store = tiles::TileStore::open(s.dir);
  const auto vectors = fullTileVectors(store, s);
  for (auto _ : state) {
    const auto w = localize::DescriptorWhitening::estimate(vectors);
    for (const auto* v : vectors) benchmark::DoNotOptimize(w.apply(*v).front());
  }
  state.counters["records"] = static_cast<double>(vectors.size());
}
BENCHMARK(BM_WhitenOneTile)->Unit(benchmark::kMillisecond)->Iterations(3);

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
