// Survey simulation throughput. Reproduce with:
//   build/tests/benchmarks/bench_survey --benchmark_counters_tabular=true
//
// BM_TypicalLine: a 4 m line at 400 MHz with a 25 ns window over a heterogeneous dry-sand scene
// with a pipe, traces 2 cm apart, full per-trace FDTD (one 2D run per trace), all threads.
// BM_LineModelOnly: sampling the scene on the line's plane (the part before the FDTD).

#include <benchmark/benchmark.h>

#include "gprmap/sim/scene.h"
#include "gprmap/sim/simulation.h"
#include "gprmap/sim/survey_line.h"

namespace {

using namespace gprmap::sim;

Scene typicalScene() {
  return Scene::fromJson(nlohmann::json::parse(R"({
    "extent": {"x_m": 4.4, "y_m": 2.0, "depth_m": 1.5},
    "soil": {"preset": "dry_sand", "heterogeneity": {"eps_r_std": 0.1, "seed": 3}},
    "objects": [{"class": "pipe", "shape": "cylinder", "p1_m": [2.0, 0.0, -0.6], "p2_m": [2.0, 2.0, -0.6],
                 "radius_m": 0.08, "material": "steel"}]
  })"), "typical scene");
}

void BM_TypicalLine(benchmark::State& state) {
  const Scene scene = typicalScene();
  LineSpec line{{0.2, 1.0}, {4.2, 1.0}, 0.02};
  AntennaSpec antenna;
  antenna.frequency_hz = 400e6;
  LineModelOptions options;
  options.time_window_s = 25e-9;
  double traces = 0.0;
  for (auto _ : state) {
    const LineModel lm = buildLineModel(scene, line, antenna, options);
    const gprmap::sim::FdtdModel model = FdtdModel::build(lm.spec, lm.traces, lm.cells);
    const SimulationResult r = simulate(model);
    traces += lm.traces;
    benchmark::DoNotOptimize(r.records.data());
    state.counters["cell_mm"] = lm.cell_m * 1e3;
    state.counters["grid_cells"] = static_cast<double>(model.nx()) * model.ny();
  }
  state.counters["traces_per_s"] = benchmark::Counter(traces, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TypicalLine)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_LineModelOnly(benchmark::State& state) {
  const Scene scene = typicalScene();
  LineSpec line{{0.2, 1.0}, {4.2, 1.0}, 0.02};
  AntennaSpec antenna;
  antenna.frequency_hz = 400e6;
  for (auto _ : state) {
    const LineModel lm = buildLineModel(scene, line, antenna, {});
    benchmark::DoNotOptimize(lm.cells.eps_r.data());
  }
}
BENCHMARK(BM_LineModelOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
