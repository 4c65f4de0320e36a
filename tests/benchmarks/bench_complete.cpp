// Completion speed: GPRNet (shipped weights, one core) against the primitive-fitting baseline on
// the same held-out scenes (4 m x 4 m, the examples of `gprmap dataset completion --seed 901`),
// with the scene area per second, from which the time per 25.6 m tile follows.

#include <benchmark/benchmark.h>

#include "gprmap/complete/evaluation.h"
#include "gprmap/complete/gprnet.h"
#include "gprmap/complete/primitives.h"
#include "gprmap/complete/sparse_synthesis.h"

namespace {

using namespace gprmap;

const std::vector<std::vector<complete::SparseApex>>& scenes() {
  static const auto inputs = [] {
    std::vector<std::vector<complete::SparseApex>> out;
    for (std::uint64_t i = 0; i < 8; ++i)
      out.push_back(complete::sparseApexes(complete::makeCompletionExample(901000 + i, {})));
    return out;
  }();
  return inputs;
}

template <typename Complete>
void run(benchmark::State& state, Complete&& complete) {
  std::size_t points = 0, scene = 0;
  for (auto _ : state) {
    const complete::DenseCloud dense = complete(scenes()[scene++ % scenes().size()]);
    points += dense.size();
    benchmark::DoNotOptimize(dense.positions.data());
  }
  constexpr double kSceneArea_m2 = 16.0;
  state.counters["m2_per_s"] = benchmark::Counter(
      kSceneArea_m2 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["dense_points"] =
      benchmark::Counter(static_cast<double>(points), benchmark::Counter::kAvgIterations);
}

void BM_GprNet(benchmark::State& state) {
  static const complete::GprNet net({}, 1);
  run(state, [](const std::vector<complete::SparseApex>& s) { return net.complete(s); });
}
BENCHMARK(BM_GprNet)->Unit(benchmark::kMillisecond);

void BM_Primitives(benchmark::State& state) {
  run(state, [](const std::vector<complete::SparseApex>& s) {
    return complete::completeWithPrimitives(s);
  });
}
BENCHMARK(BM_Primitives)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
