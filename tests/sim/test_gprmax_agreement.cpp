// Agreement with gprMax 3.1.7 itself on the reference models in ../shared/reference/gprmax/: the
// same input file simulated by gprmap must reproduce gprMax's Ez for every trace.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../support/trace_compare.h"
#include "gprmap/io/gprmax_output.h"
#include "gprmap/sim/fdtd_model.h"
#include "gprmap/sim/gprmax_input.h"
#include "gprmap/sim/simulation.h"

namespace gprmap {
namespace {

// The acceptance bounds: per trace, max |Ez - Ez_ref| at most 5 % of the reference peak
// (raw and after mean-trace removal) and correlation at least 0.99.
constexpr double kMaxRelativeDifference = 0.05;
constexpr double kMinCorrelation = 0.99;
// What gprmap reaches, with a margin for float32 round-off: the worst trace differs from gprMax's
// by 6.5e-6 of the peak (mixed clay, background removed; 2026-12-25) and every correlation is 1 to
// six digits. A broken discretization detail (dielectric averaging at boundaries, the source cell,
// the PML) moves the traces far more than this and fails here long before the bound.
constexpr double kReachedRelativeDifference = 1e-4;
constexpr double kReachedCorrelation = 0.99999;

const std::filesystem::path kReference = std::filesystem::path(GPRMAP_REFERENCE_DIR) / "gprmax";

void expectAgreement(const std::string& model_name, const std::string& output_name) {
  const auto model_path = kReference / model_name;
  const auto ref_path = kReference / output_name;
  ASSERT_TRUE(std::filesystem::exists(model_path)) << model_path;
  const io::GprMaxOutput ref = io::readGprMaxOutput(ref_path);
  const sim::ModelSpec spec = sim::parseGprMaxInput(model_path);
  const sim::FdtdModel model = sim::FdtdModel::build(spec, static_cast<int>(ref.traces));
  ASSERT_EQ(model.iterations(), ref.iterations);
  ASSERT_DOUBLE_EQ(model.dt_s(), ref.dt_s);
  const io::GprMaxOutput out = sim::toGprMaxOutput(model, sim::simulate(model));

  const auto samples = static_cast<std::size_t>(ref.iterations);
  const auto traces = static_cast<std::size_t>(ref.traces);
  const test::BscanAgreement a = test::agreement(out.rxs[0].components.at("Ez"),
                                                 ref.rxs[0].components.at("Ez"), samples, traces);
  std::cout << model_name << ": max diff " << 100 * a.max_rel_diff << " % of peak, min corr "
            << a.min_correlation;
  if (traces > 1) {
    std::cout << "; background removed: max diff " << 100 * a.max_rel_diff_bg << " %, min corr "
              << a.min_correlation_bg;
  }
  std::cout << "\n";
  EXPECT_LE(a.max_rel_diff, kMaxRelativeDifference);
  EXPECT_GE(a.min_correlation, kMinCorrelation);
  EXPECT_LE(a.max_rel_diff, kReachedRelativeDifference);
  EXPECT_GE(a.min_correlation, kReachedCorrelation);
  if (traces > 1) {
    EXPECT_LE(a.max_rel_diff_bg, kMaxRelativeDifference);
    EXPECT_GE(a.min_correlation_bg, kMinCorrelation);
    EXPECT_LE(a.max_rel_diff_bg, kReachedRelativeDifference);
    EXPECT_GE(a.min_correlation_bg, kReachedCorrelation);
  }
}

TEST(GprMaxAgreement, AscanPipeSand) {
  expectAgreement("ascan_pipe_sand.in", "ascan_pipe_sand.out");
}

TEST(GprMaxAgreement, BscanPipeSand) {
  expectAgreement("bscan_pipe_sand.in", "bscan_pipe_sand_merged.out");
}

TEST(GprMaxAgreement, BscanMixedClay) {
  expectAgreement("bscan_mixed_clay.in", "bscan_mixed_clay_merged.out");
}

}  // namespace
}  // namespace gprmap
