// Survey simulation throughput. Reproduce with:
//   build/tests/benchmarks/bench_survey --benchmark_counters_tabular=true
//
// BM_TypicalLine: a 4 m line at 400 MHz with a 25 ns window over a heterogeneous dry-sand scene
// with a pipe, traces 2 cm apart, full per-trace FDTD (one 2D run per trace), all threads.
// BM_FastLine: the same line in fast mode (exploding reflector, one run); counters: traces/s and
//   the correlation of its background-removed envelope section with the full mode's.
// BM_LineModelOnly: sampling the scene on the line's plane (the part before the FDTD).
// BM_LineGroundTruth: the line's labels (ground_truth.h: every trace's rays to every boundary cell
//   of the pipe, through the smoothed heterogeneous index), the part after the FDTD.

#include <benchmark/benchmark.h>

#include <cmath>

#include "gprmap/io/gprmax_output.h"
#include "gprmap/proc/filters.h"
#include "gprmap/sim/ground_truth.h"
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
  })"),
                         "typical scene");
}

/// The typical line's model: 4 m at 400 MHz with a 25 ns window, traces 2 cm apart.
LineModel typicalLineModel(const Scene& scene) {
  AntennaSpec antenna;
  antenna.frequency_hz = 400e6;
  LineModelOptions options;
  options.time_window_s = 25e-9;
  return buildLineModel(scene, LineSpec{{0.2, 1.0}, {4.2, 1.0}, 0.02}, antenna, options);
}

void BM_TypicalLine(benchmark::State& state) {
  const Scene scene = typicalScene();
  double traces = 0.0;
  for (auto _ : state) {
    const LineModel lm = typicalLineModel(scene);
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

gprmap::Radargram envelopeSection(gprmap::Radargram rg) {
  gprmap::proc::removeBackground(rg);
  gprmap::proc::envelope(rg);
  return rg;
}

void BM_FastLine(benchmark::State& state) {
  const Scene scene = typicalScene();
  double traces = 0.0;
  gprmap::Radargram fast;
  LineModel lm;
  for (auto _ : state) {
    lm = typicalLineModel(scene);
    const LineModel erm = explodingReflectorModel(lm);
    const FdtdModel model = FdtdModel::build(erm.spec, 1, erm.cells);
    const SimulationResult r = simulate(model);
    fast = gprmap::Radargram(static_cast<std::size_t>(model.iterations()), r.records[0].size(),
                             model.dt_s());
    for (std::size_t t = 0; t < r.records[0].size(); ++t) {
      std::copy(r.records[0][t].ez.begin(), r.records[0][t].ez.end(), fast.trace(t));
    }
    traces += lm.traces;
  }
  state.counters["traces_per_s"] = benchmark::Counter(traces, benchmark::Counter::kIsRate);
  // Departure from the full mode, once, outside the timing: correlation of the two envelope
  // sections after background removal (the direct wave and the offset removed from the picture).
  const FdtdModel full_model = FdtdModel::build(lm.spec, lm.traces, lm.cells);
  const gprmap::Radargram full = envelopeSection(
      gprmap::io::toRadargram(toGprMaxOutput(full_model, simulate(full_model)), "full"));
  const gprmap::Radargram f = envelopeSection(fast);
  const std::size_t skip = static_cast<std::size_t>(3e-9 / full.dt_s());  // past the direct wave
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t t = 0; t < full.traces(); ++t)
    for (std::size_t s = skip; s < std::min(full.samples(), f.samples()); ++s) {
      sxy += full.at(s, t) * f.at(s, t);
      sxx += full.at(s, t) * full.at(s, t);
      syy += f.at(s, t) * f.at(s, t);
    }
  state.counters["envelope_correlation_vs_full"] = sxy / std::sqrt(sxx * syy);
}
BENCHMARK(BM_FastLine)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_LineModelOnly(benchmark::State& state) {
  const Scene scene = typicalScene();
  for (auto _ : state) {
    const LineModel lm = typicalLineModel(scene);
    benchmark::DoNotOptimize(lm.cells.eps_r.data());
  }
}
BENCHMARK(BM_LineModelOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LineGroundTruth(benchmark::State& state) {
  const Scene scene = typicalScene();
  const LineModel lm = typicalLineModel(scene);
  for (auto _ : state) {
    const std::vector<HyperbolaTruth> truth = lineGroundTruth(scene, lm, 25.0);
    benchmark::DoNotOptimize(truth.data());
  }
}
BENCHMARK(BM_LineGroundTruth)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
