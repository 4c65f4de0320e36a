// Hyperbola detection per B-scan on one core. Reproduce with:
//   build/tests/benchmarks/bench_detect --benchmark_counters_tabular=true
//
// The line: the bundled street-crossing scene's survey line (examples/), simulated in fast mode
// once (a 2.6 m line, 66 traces at 4 cm, 16 ns), and gprMax's own mixed-clay B-scan (40 traces).
// BM_Prepare: conditioning and the network image (both detectors need it).
// BM_Classical: the classical detector on the prepared B-scan (the baseline).
// BM_ParNet: the network's candidates (forward pass, decoding, NMS) on the same, one thread.
// BM_Detect<Method>: prepare + candidates + physical fits, what `gprmap detect` does per line.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gprmap/detect/detector.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/survey.h"

namespace {

using namespace gprmap;
namespace fs = std::filesystem;

struct Line {
  Radargram radargram;
  detect::BscanPrepOptions prep;
};

const Line& streetCrossing() {
  static const Line line = [] {
    const fs::path src = fs::path(GPRMAP_SOURCE_DIR) / "examples";
    const sim::Scene scene = sim::Scene::load(src / "scenes" / "street_crossing.json");
    const fs::path plan_path = src / "surveys" / "street_crossing_line.json";
    const sim::SurveyPlan plan = sim::SurveyPlan::load(plan_path, scene);
    const fs::path folder = fs::temp_directory_path() / "gprmap_bench_detect";
    sim::SurveySimulationOptions o;
    o.mode = sim::SurveySimulationOptions::Mode::kFast;
    sim::simulateSurvey(scene, plan, nlohmann::json::parse(std::ifstream(plan_path)), folder, o);
    Line l;
    l.radargram = io::readGprFile(folder / "line_000.out").channels.at(0);
    l.prep.antenna_height_m = plan.antenna.height_m;
    return l;
  }();
  return line;
}

const Line& mixedClay() {
  static const Line line = [] {
    Line l;
    l.radargram =
        io::readGprFile(fs::path(GPRMAP_REFERENCE_DIR) / "gprmax" / "bscan_mixed_clay_merged.out")
            .channels.at(0);
    l.prep.trace_spacing_m = 0.03;
    l.prep.offset_m = 0.06;
    l.prep.antenna_height_m = 0.01;
    return l;
  }();
  return line;
}

const Line& lineOf(int which) { return which == 0 ? streetCrossing() : mixedClay(); }

void setLabel(benchmark::State& state, const Line& l) {
  state.SetLabel(std::to_string(l.radargram.traces()) + " traces x " +
                 std::to_string(l.radargram.samples()) + " samples");
}

void BM_Prepare(benchmark::State& state) {
  const Line& l = lineOf(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(detect::prepareBscan(l.radargram, l.prep, "bench"));
  setLabel(state, l);
}

void BM_Classical(benchmark::State& state) {
  const Line& l = lineOf(static_cast<int>(state.range(0)));
  const detect::PreparedBscan b = detect::prepareBscan(l.radargram, l.prep, "bench");
  for (auto _ : state) benchmark::DoNotOptimize(detect::detectClassical(b, {}));
  setLabel(state, l);
}

void BM_ParNet(benchmark::State& state) {
  const Line& l = lineOf(static_cast<int>(state.range(0)));
  const detect::PreparedBscan b = detect::prepareBscan(l.radargram, l.prep, "bench");
  detect::ParNetOptions o;
  o.threads = 1;
  const detect::ParNetDetector net(detect::defaultParNetWeights(), o);
  for (auto _ : state) benchmark::DoNotOptimize(net.detect(b));
  setLabel(state, l);
}

// The apex classifier on one line's ParNet detections (their patches and one batched pass).
void BM_ApexClassifier(benchmark::State& state) {
  const Line& l = lineOf(static_cast<int>(state.range(0)));
  detect::DetectorOptions o;
  o.parnet.threads = 1;
  o.classify_apexes = false;
  const detect::DetectionResult r =
      detect::HyperbolaDetector(o).detect(l.radargram, l.prep, "bench");
  const detect::ApexClassifier classifier(detect::defaultApexClassifierWeights(), 1);
  for (auto _ : state) {
    std::vector<detect::Detection> detections = r.detections;  // unclassed: classify skips none
    classifier.classify(r.bscan, detections);
    benchmark::DoNotOptimize(detections.data());
  }
  state.counters["hyperbolas"] = static_cast<double>(r.detections.size());
  setLabel(state, l);
}

void BM_Detect(benchmark::State& state, detect::DetectMethod method) {
  const Line& l = lineOf(static_cast<int>(state.range(0)));
  detect::DetectorOptions o;
  o.method = method;
  o.parnet.threads = 1;
  const detect::HyperbolaDetector detector(o);
  std::size_t found = 0;
  for (auto _ : state) found = detector.detect(l.radargram, l.prep, "bench").detections.size();
  state.counters["hyperbolas"] = static_cast<double>(found);
  setLabel(state, l);
}

BENCHMARK(BM_Prepare)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Classical)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParNet)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ApexClassifier)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Detect, classical, detect::DetectMethod::kClassical)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Detect, parnet, detect::DetectMethod::kParNet)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
