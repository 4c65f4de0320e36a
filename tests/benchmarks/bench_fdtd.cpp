// FDTD engine speed. Reproduce with: tools/dev.sh bench
//
// BM_BscanPipeSand: the 30-trace reference B-scan (bscan_pipe_sand.in), end to end, with 1 and
//   with 2 threads; counters: cell updates per second and the speed-up over gprMax 3.1.7's
//   13.8 s (1 thread, same machine class, ../shared/reference/README.md).
// BM_TraceKernel: one trace of the same model on one thread (the per-core kernel rate).
// BM_NaiveKernel: the baseline measured side by side: a straightforward TMz update of the same
//   grid (per-cell material lookup, no PML), as a first FDTD implementation would write it.

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>

#include "gprmap/sim/fdtd_model.h"
#include "gprmap/sim/gprmax_input.h"
#include "gprmap/sim/simulation.h"

namespace {

using namespace gprmap;
constexpr double kGprMaxSeconds = 13.8;  // gprMax 3.1.7, 1 thread, bscan_pipe_sand.in, 30 traces

const sim::FdtdModel& pipeSandModel() {
  static const sim::FdtdModel model =
      sim::FdtdModel::build(sim::parseGprMaxInput(std::filesystem::path(GPRMAP_REFERENCE_DIR) /
                                                  "gprmax" / "bscan_pipe_sand.in"),
                            30);
  return model;
}

double peakRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

void BM_BscanPipeSand(benchmark::State& state) {
  const sim::FdtdModel& model = pipeSandModel();
  sim::SimulationOptions options;
  options.threads = static_cast<int>(state.range(0));
  double cells = 0.0, seconds = 0.0;
  std::size_t grid_bytes = 0;
  for (auto _ : state) {
    const sim::SimulationResult r = sim::simulate(model, options);
    cells += r.cell_updates;
    seconds += r.wall_s;
    grid_bytes = r.grid_bytes;
    benchmark::DoNotOptimize(r.records.data());
  }
  state.counters["Mcell_updates_per_s"] = cells / seconds / 1e6;
  state.counters["bscan_s"] = seconds / static_cast<double>(state.iterations());
  state.counters["speedup_vs_gprMax"] =
      kGprMaxSeconds / (seconds / static_cast<double>(state.iterations()));
  state.counters["grid_MiB"] = static_cast<double>(grid_bytes) / (1024.0 * 1024.0);
  state.counters["peak_rss_MiB"] = peakRssMiB();
}
BENCHMARK(BM_BscanPipeSand)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

void BM_TraceKernel(benchmark::State& state) {
  const sim::FdtdModel& model = pipeSandModel();
  sim::FdtdSolver solver(model);
  int trace = 0;
  for (auto _ : state) {
    auto records = solver.run(trace++ % model.traces());
    benchmark::DoNotOptimize(records.data());
  }
  const double cells = static_cast<double>(model.iterations()) * model.nx() * model.ny();
  state.counters["Mcell_updates_per_s"] = benchmark::Counter(
      cells * static_cast<double>(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TraceKernel)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_NaiveKernel(benchmark::State& state) {
  const sim::FdtdModel& model = pipeSandModel();
  const int nx = model.nx(), ny = model.ny(), s = model.stride();
  const auto& mats = model.materials();
  std::vector<float> ca(mats.size()), cb(mats.size());
  const auto& id = model.ezMaterial();
  for (std::size_t k = 0; k < model.fieldSize(); ++k) {  // the model's real per-edge coefficients
    ca[id[k]] = model.ezCa()[k];
    cb[id[k]] = model.ezCb()[k];
  }
  std::vector<float> ez(model.fieldSize()), hx(model.fieldSize()), hy(model.fieldSize());
  const float rdx = static_cast<float>(1.0 / model.dx()),
              rdy = static_cast<float>(1.0 / model.dy());
  const float db = model.hxDb()[0];
  const auto src =
      static_cast<std::size_t>(model.sourceNode(0, 0).i) * s + model.sourceNode(0, 0).j;
  for (auto _ : state) {
    std::fill(ez.begin(), ez.end(), 0.0f);
    std::fill(hx.begin(), hx.end(), 0.0f);
    std::fill(hy.begin(), hy.end(), 0.0f);
    for (int n = 0; n < model.iterations(); ++n) {
      for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
          if (i > 0) hx[i * s + j] -= db * rdy * (ez[i * s + j + 1] - ez[i * s + j]);
          if (j > 0) hy[i * s + j] += db * rdx * (ez[(i + 1) * s + j] - ez[i * s + j]);
        }
      for (int i = 1; i < nx; ++i)
        for (int j = 1; j < ny; ++j) {
          const std::uint32_t m = id[i * s + j];
          ez[i * s + j] =
              ca[m] * ez[i * s + j] + cb[m] * (rdx * (hy[i * s + j] - hy[(i - 1) * s + j]) -
                                               rdy * (hx[i * s + j] - hx[i * s + j - 1]));
        }
      ez[src] -=
          model.sourceSignal(0)[n] * cb[id[src]] / static_cast<float>(model.dx() * model.dy());
    }
    benchmark::DoNotOptimize(ez.data());
  }
  const double cells = static_cast<double>(model.iterations()) * nx * ny;
  state.counters["Mcell_updates_per_s"] = benchmark::Counter(
      cells * static_cast<double>(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NaiveKernel)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
