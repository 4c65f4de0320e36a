// The link classifier on a large synthetic survey. Reproduce with:
//   build/tests/benchmarks/bench_classify --benchmark_counters_tabular=true
//
// BM_ClassifyByLinking/tracked: 60 parallel lines 0.5 m apart and 30 m long, crossed by 40
//   straight utilities at random headings and depths (apexes 2 cm off their true crossing) and
//   400 stones, each seen by one line: about 2400 apexes. Tracked runs, then nearest neighbours
//   (the default).
// BM_ClassifyByLinking/nearest_only: the same apexes, mutual nearest neighbours alone (before).
// BM_LongRun/tracked and /nearest_only: the worst case of a run's growth, one utility crossing
//   2000 lines 0.5 m apart (2000 apexes in one run).
// BM_Clutter/tracked and /nearest_only: 1600 apexes on 8 lines within one square metre.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "gprmap/survey/classify.h"

namespace {

using gprmap::survey::SparsePoint;

std::vector<SparsePoint> largeSurvey() {
  constexpr int kLines = 60;
  constexpr double kSpacing_m = 0.5, kLength_m = 30.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<SparsePoint> points;
  const auto add = [&](double x, double line, double z) {
    SparsePoint p;
    p.position_P = {x + noise(rng), line * kSpacing_m, z + noise(rng)};
    p.line = static_cast<int>(line);
    points.push_back(p);
  };
  for (int u = 0; u < 40; ++u) {
    const double heading = (30.0 + 120.0 * unit(rng)) * M_PI / 180.0;
    const double x0 = kLength_m * unit(rng), depth = 0.3 + 0.9 * unit(rng);
    for (int l = 0; l < kLines; ++l) {
      const double x = x0 + (l * kSpacing_m - 15.0) / std::tan(heading);
      if (x >= 0.0 && x <= kLength_m) add(x, l, -depth);
    }
  }
  for (int s = 0; s < 400; ++s)
    add(kLength_m * unit(rng), std::floor(kLines * unit(rng)), -0.3 - 0.9 * unit(rng));
  return points;
}

std::vector<SparsePoint> longRun() {
  std::vector<SparsePoint> points;
  for (int l = 0; l < 2000; ++l) {
    SparsePoint p;
    p.position_P = {3.0 + 0.2 * l, 0.5 * l, -0.6};
    p.line = l;
    points.push_back(p);
  }
  return points;
}

std::vector<SparsePoint> clutter() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<SparsePoint> points;
  for (int k = 0; k < 1600; ++k) {
    SparsePoint p;
    p.position_P = {unit(rng), unit(rng), -0.5 - 0.1 * unit(rng)};
    p.line = k % 8;
    points.push_back(p);
  }
  return points;
}

void classifyAll(benchmark::State& state, const std::vector<SparsePoint>& survey, bool track_runs) {
  gprmap::survey::LinkClassifierOptions options;
  options.track_runs = track_runs;
  int runs = 0;
  for (auto _ : state) {
    std::vector<SparsePoint> points = survey;
    runs = gprmap::survey::classifyByLinking(points, options);
    benchmark::DoNotOptimize(points.data());
  }
  state.counters["apexes"] = static_cast<double>(survey.size());
  state.counters["runs"] = runs;
}
void BM_ClassifyByLinking(benchmark::State& state, bool track_runs) {
  classifyAll(state, largeSurvey(), track_runs);
}
void BM_LongRun(benchmark::State& state, bool track_runs) {
  classifyAll(state, longRun(), track_runs);
}
void BM_Clutter(benchmark::State& state, bool track_runs) {
  classifyAll(state, clutter(), track_runs);
}
BENCHMARK_CAPTURE(BM_ClassifyByLinking, tracked, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_ClassifyByLinking, nearest_only, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_LongRun, tracked, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_LongRun, nearest_only, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Clutter, tracked, true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Clutter, nearest_only, false)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
