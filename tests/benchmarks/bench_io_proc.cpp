// Readers, conversion and the processing chain. Reproduce with:
//   build/tests/benchmarks/bench_io_proc --benchmark_counters_tabular=true
//
// BM_RawRead: the baseline, reading the file's bytes into memory (page cache) and nothing else.
// BM_Read<Format>: the reader on the same file; bytes/s comparable with the baseline.
// BM_Fingerprint<Format>: the survey fingerprint's read of the same line's files (the B-scan and
//   the companions the reader takes: DZT alone, DT1 + HD + GPS.xyz), `run`'s extra pass over them.
// BM_ConvertDztToSegy: read the DZT and write it as SEG-Y (to /tmp).
// BM_Chain1000x512: dewow, background removal, band-pass, SEC gain and Kirchhoff migration of a
//   synthetic 1000-trace x 512-sample line with point diffractors; BM_Stolt1000x512 alone.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gprmap/core/file_checksum.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/proc/filters.h"
#include "gprmap/proc/migration.h"

namespace {

using namespace gprmap;
namespace fs = std::filesystem;

const fs::path kReal = fs::path(GPRMAP_REFERENCE_DIR) / "realdata";
const fs::path kDzt = kReal / "GPRPy_GSSI" / "FILE____032.DZT";
const fs::path kDt1 = kReal / "GPRPy_SnS_ComOffs" / "XLINE00.DT1";

void BM_RawRead(benchmark::State& state, fs::path path) {
  const auto size = fs::file_size(path);
  std::vector<char> buffer(size);
  for (auto _ : state) {
    std::ifstream in(path, std::ios::binary);
    in.read(buffer.data(), static_cast<std::streamsize>(size));
    benchmark::DoNotOptimize(buffer.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * size));
}
BENCHMARK_CAPTURE(BM_RawRead, dzt, kDzt);
BENCHMARK_CAPTURE(BM_RawRead, dt1, kDt1);

void BM_Read(benchmark::State& state, fs::path path) {
  const auto size = fs::file_size(path);
  for (auto _ : state) {
    io::GprFile f = io::readGprFile(path);
    benchmark::DoNotOptimize(f.channels.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * size));
}
BENCHMARK_CAPTURE(BM_Read, dzt, kDzt);
BENCHMARK_CAPTURE(BM_Read, dt1, kDt1);

void BM_Fingerprint(benchmark::State& state, std::vector<fs::path> files) {
  std::uintmax_t size = 0;
  for (const fs::path& f : files) size += fs::file_size(f);
  for (auto _ : state) {
    std::string fingerprint = filesFingerprint(files);
    benchmark::DoNotOptimize(fingerprint.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * size));
}
BENCHMARK_CAPTURE(BM_Fingerprint, dzt, std::vector<fs::path>{kDzt});
BENCHMARK_CAPTURE(BM_Fingerprint, dt1,
                  std::vector<fs::path>{kDt1, kReal / "GPRPy_SnS_ComOffs" / "XLINE00.HD",
                                        kReal / "GPRPy_SnS_ComOffs" / "GPS.xyz"});

void BM_ConvertDztToSegy(benchmark::State& state) {
  const auto size = fs::file_size(kDzt);
  const fs::path out = fs::temp_directory_path() / "gprmap_bench.sgy";
  for (auto _ : state) {
    io::GprFile f = io::readGprFile(kDzt);
    io::writeGprFile(f.channels[0], out, io::GprFormat::kSegy);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * size));
  fs::remove(out);
}
BENCHMARK(BM_ConvertDztToSegy)->Unit(benchmark::kMillisecond);

/// 1000 traces x 512 samples (0.1 ns, 2 cm apart) with five point diffractors at v = 0.1 m/ns.
Radargram syntheticLine() {
  Radargram rg(512, 1000, 0.1e-9);
  rg.traceSpacing_m() = 0.02;
  const double v = 0.1;  // m/ns
  for (int k = 0; k < 5; ++k) {
    const double x0 = 2.0 + 4.0 * k, z0 = 0.5 + 0.3 * k;
    for (std::size_t t = 0; t < rg.traces(); ++t) {
      const double x = 0.02 * t;
      const double tt = 2.0 * std::hypot(x - x0, z0) / v;  // ns
      for (std::size_t s = 0; s < rg.samples(); ++s) {
        const double d = (s * 0.1 - tt) / 0.5;
        rg.at(s, t) += static_cast<float>((1.0 - 2.0 * d * d) * std::exp(-d * d));
      }
    }
  }
  return rg;
}

void BM_Chain1000x512(benchmark::State& state) {
  const Radargram line = syntheticLine();
  proc::MigrationOptions mig;
  mig.velocity_m_per_ns = 0.1;
  mig.max_angle_deg = static_cast<double>(state.range(0));
  proc::BandpassOptions bp;
  bp.low_mhz = 200;
  bp.high_mhz = 1500;
  for (auto _ : state) {
    Radargram rg = line;
    proc::dewow(rg, {});
    proc::removeBackground(rg, {});
    proc::bandpass(rg, bp);
    proc::secGain(rg, {});
    proc::kirchhoffMigration(rg, mig);
    benchmark::DoNotOptimize(rg.data().data());
  }
}
BENCHMARK(BM_Chain1000x512)->Arg(60)->Arg(89)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Stolt1000x512(benchmark::State& state) {
  const Radargram line = syntheticLine();
  proc::MigrationOptions mig;
  mig.velocity_m_per_ns = 0.1;
  for (auto _ : state) {
    Radargram rg = line;
    proc::stoltMigration(rg, mig);
    benchmark::DoNotOptimize(rg.data().data());
  }
}
BENCHMARK(BM_Stolt1000x512)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
