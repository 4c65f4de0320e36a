// Physics checks of the FDTD engine against known answers: the analytic field of a line source in
// free space, mirror symmetry, PML absorption, and run-to-run determinism across threads.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "../support/trace_compare.h"
#include "gprmap/core/error.h"
#include "gprmap/core/units.h"
#include "gprmap/sim/fdtd_model.h"
#include "gprmap/sim/gprmax_input.h"
#include "gprmap/sim/simulation.h"

namespace gprmap::sim {
namespace {

constexpr double kDx = 0.005;

/// A free-space model with a Ricker line source at (sx, sy) and the given receivers.
std::string freeSpaceModel(double size_m, double time_window_s, double sx, double sy,
                           const std::vector<std::pair<double, double>>& receivers,
                           double frequency_hz = 1e9, int pml = 10) {
  std::string text = fmt::format(
      "#domain: {0} {0} {1}\n#dx_dy_dz: {1} {1} {1}\n#time_window: {2}\n"
      "#waveform: ricker 1 {3} w\n#hertzian_dipole: z {4} {5} 0 w\n#pml_cells: {6}\n",
      size_m, kDx, time_window_s, frequency_hz, sx, sy, pml);
  for (const auto& [x, y] : receivers) text += fmt::format("#rx: {} {} 0\n", x, y);
  return text;
}

/// Ez of an infinite line current I(t) in a lossless medium of relative permittivity eps_r at
/// distance rho: Ez = -(mu0 / 2 pi) * integral_0^inf I'(t - (rho / v) cosh u) du with
/// v = c / sqrt(eps_r) (the 2D Green's function of the wave equation).
double analyticEz(const Waveform& w, double rho, double t, double delay_s, double eps_r = 1.0) {
  const double c = units::kSpeedOfLight_m_per_s / std::sqrt(eps_r);
  const double arrival = rho / c;
  if (t <= arrival) return 0.0;
  const double u_max = std::acosh(t / arrival);
  const int n = 4000;
  const double du = u_max / n, h = 1e-14;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double tau = t - arrival * std::cosh(k * du) - delay_s;
    const double di = (w.value(tau + h) - w.value(tau - h)) / (2 * h);
    sum += (k == 0 || k == n ? 0.5 : 1.0) * di;
  }
  return -units::kMu0_H_per_m / (2.0 * units::kPi) * sum * du;
}

TEST(FdtdPhysics, FreeSpaceLineSourceMatchesTheAnalyticField) {
  // 30 cells along x and 20 x 20 cells along the diagonal from the source.
  const double cx = 0.5, cy = 0.5;
  const std::vector<std::pair<double, double>> rx = {{cx + 0.15, cy}, {cx + 0.10, cy + 0.10}};
  const ModelSpec spec = parseGprMaxInputText(freeSpaceModel(1.0, 4e-9, cx, cy, rx), "free.in");
  const FdtdModel model = FdtdModel::build(spec, 1);
  const SimulationResult result = simulate(model);
  const Waveform& w = spec.waveforms[0];
  // The Hertzian dipole adds J(n dt) in the E update that completes step n + 1, i.e. half a step
  // after the time the leapfrog scheme centres the current on.
  const double source_delay_s = 0.5 * model.dt_s();

  // Numerical dispersion (60 cells per wavelength at 1 GHz in vacuum, so a phase error well below
  // 1 % over 30 cells) and the single-cell source bound the agreement; measured 0.2-0.3 %.
  constexpr double kMaxRelativeError = 0.01;
  constexpr double kMinCorrelation = 0.998;
  for (std::size_t r = 0; r < rx.size(); ++r) {
    const double rho = std::hypot(rx[r].first - cx, rx[r].second - cy);
    const std::vector<float>& sim = result.records[0][r].ez;
    std::vector<double> exact(sim.size()), simd(sim.begin(), sim.end());
    for (std::size_t n = 0; n < sim.size(); ++n) {
      exact[n] = analyticEz(w, rho, n * model.dt_s(), source_delay_s);
    }
    double max_err = 0.0, corr = 0.0;
    test::compareTraces(simd, exact, sim.size(), 1, max_err, corr);
    std::cout << "rho " << rho << " m: max error " << 100 * max_err << " % of peak, correlation "
              << corr << "\n";
    EXPECT_LE(max_err, kMaxRelativeError) << "receiver " << r;
    EXPECT_GE(corr, kMinCorrelation) << "receiver " << r;
  }
}

TEST(FdtdPhysics, LineSourceInADielectricMatchesTheAnalyticField) {
  // The whole domain filled with eps_r = 4: half the speed, the same amplitude law. At 1 GHz the
  // wavelength is 30 cells, so numerical dispersion is larger than in vacuum; measured 2.0 %.
  constexpr double kEpsR = 4.0;
  constexpr double kMaxRelativeError = 0.03;
  constexpr double kMinCorrelation = 0.998;
  const double cx = 0.5, cy = 0.5;
  std::string text = freeSpaceModel(1.0, 5e-9, cx, cy, {{cx + 0.1, cy}});
  text += fmt::format("#material: {} 0 1 0 glass\n#box: 0 0 0 1 1 {} glass\n", kEpsR, kDx);
  const ModelSpec spec = parseGprMaxInputText(text, "dielectric.in");
  const FdtdModel model = FdtdModel::build(spec, 1);
  const SimulationResult result = simulate(model);
  const std::vector<float>& sim = result.records[0][0].ez;
  std::vector<double> exact(sim.size()), simd(sim.begin(), sim.end());
  for (std::size_t n = 0; n < sim.size(); ++n) {
    exact[n] = analyticEz(spec.waveforms[0], 0.1, n * model.dt_s(), 0.5 * model.dt_s(), kEpsR);
  }
  double max_err = 0.0, corr = 0.0;
  test::compareTraces(simd, exact, sim.size(), 1, max_err, corr);
  std::cout << "eps_r 4: max error " << 100 * max_err << " % of peak, correlation " << corr << "\n";
  EXPECT_LE(max_err, kMaxRelativeError);
  EXPECT_GE(corr, kMinCorrelation);
}

TEST(FdtdPhysics, MirrorSymmetricReceiversRecordTheSameField) {
  // Source on the centre node of a square domain with a centred dielectric cylinder: receivers at
  // mirrored positions must see identical fields.
  std::string text =
      freeSpaceModel(0.6, 5e-9, 0.3, 0.3, {{0.2, 0.3}, {0.4, 0.3}, {0.3, 0.2}, {0.3, 0.4}});
  text += "#material: 5 0.01 1 0 soil\n#cylinder: 0.3 0.3 0 0.3 0.3 0.005 0.04 soil\n";
  const FdtdModel model = FdtdModel::build(parseGprMaxInputText(text, "sym.in"), 1);
  const SimulationResult result = simulate(model);
  const auto& rec = result.records[0];
  float peak = 0.0f;
  for (float v : rec[0].ez) peak = std::max(peak, std::fabs(v));
  ASSERT_GT(peak, 0.0f);
  // Float32 rounding differs with the order of operations on either side.
  constexpr float kRelativeTolerance = 1e-4f;
  for (std::size_t r = 1; r < rec.size(); ++r) {
    for (std::size_t n = 0; n < rec[0].ez.size(); ++n) {
      ASSERT_NEAR(rec[r].ez[n], rec[0].ez[n], kRelativeTolerance * peak)
          << "rx " << r << " n " << n;
    }
  }
}

TEST(FdtdPhysics, PmlAbsorbsOutgoingWaves) {
  // Empty 0.6 m domain, 10-cell PML: once the direct pulse has passed the receiver, everything it
  // records is reflection from the boundaries; it must stay below -40 dB of the direct peak.
  const double cx = 0.3, cy = 0.3;
  const ModelSpec spec =
      parseGprMaxInputText(freeSpaceModel(0.6, 15e-9, cx, cy, {{cx + 0.05, cy}}), "pml.in");
  const FdtdModel model = FdtdModel::build(spec, 1);
  const SimulationResult result = simulate(model);
  const std::vector<float>& ez = result.records[0][0].ez;
  float peak = 0.0f;
  for (float v : ez) peak = std::max(peak, std::fabs(v));
  // The pulse (Ricker, 1 GHz) lasts about 2 sqrt(2) / f; it passes the receiver by 3.5 ns.
  const auto late = static_cast<std::size_t>(3.5e-9 / model.dt_s());
  float late_max = 0.0f;
  for (std::size_t n = late; n < ez.size(); ++n) late_max = std::max(late_max, std::fabs(ez[n]));
  const double level_db = 20.0 * std::log10(late_max / peak);
  std::cout << "late-time level " << level_db << " dB of the peak\n";
  EXPECT_LT(level_db, -40.0);
}

TEST(FdtdPhysics, ThreadCountDoesNotChangeTheResult) {
  std::string text = freeSpaceModel(0.5, 3e-9, 0.1, 0.3, {{0.15, 0.3}});
  text +=
      "#src_steps: 0.02 0 0\n#rx_steps: 0.02 0 0\n#material: 4 0.01 1 0 s\n"
      "#box: 0 0 0 0.5 0.25 0.005 s\n#cylinder: 0.25 0.15 0 0.25 0.15 0.005 0.03 pec\n";
  const FdtdModel model = FdtdModel::build(parseGprMaxInputText(text, "threads.in"), 6);
  SimulationOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const SimulationResult a = simulate(model, one), b = simulate(model, two);
  EXPECT_EQ(b.threads_used, 2);
  for (int t = 0; t < 6; ++t) EXPECT_EQ(a.records[t][0].ez, b.records[t][0].ez) << "trace " << t;
  // The pipe makes the traces differ from each other.
  EXPECT_NE(a.records[0][0].ez, a.records[5][0].ez);
}

TEST(FdtdPhysics, CancellationStopsTheRun) {
  const FdtdModel model = FdtdModel::build(
      parseGprMaxInputText(freeSpaceModel(0.5, 3e-9, 0.25, 0.25, {{0.3, 0.25}}), "c.in"), 4);
  CancellationToken token;
  token.cancel();
  Progress progress("simulate", 4, {}, &token);
  EXPECT_THROW(simulate(model, {}, &progress), CancelledError);
}

}  // namespace
}  // namespace gprmap::sim
