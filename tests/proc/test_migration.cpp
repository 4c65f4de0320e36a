// Migration focuses: on gprMax's own B-scan of a PEC pipe in dry sand (eps_r 3, so the true
// velocity is c / sqrt(3)), migrating with the true velocity collapses the hyperbola to a spot at
// the pipe's top whose width is at most a third of the unmigrated hyperbola's.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "gprmap/core/units.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/proc/filters.h"
#include "gprmap/proc/migration.h"

namespace gprmap::proc {
namespace {

// bscan_pipe_sand.in: traces 2 cm apart, Tx at 0.175 + 0.02 k, Rx 5 cm further, antennas 1 cm
// above the sand surface (y = 0.55 m), pipe of radius 4 cm centred at (0.5 m, 0.30 m).
constexpr double kTraceSpacing_m = 0.02;
constexpr double kFirstMidpoint_m = 0.2;
constexpr double kPipeX_m = 0.5;
constexpr double kPipeTopBelowAntenna_m = 0.56 - 0.34;
constexpr double kOffset_m = 0.05;
// The bounds: peak within 2 cm of the pipe top, spot at most a third as wide.
constexpr double kMaxPeakError_m = 0.02;
constexpr double kMaxWidthRatio = 1.0 / 3.0;

const double kVelocity_m_per_ns = units::kSpeedOfLight_m_per_s / std::sqrt(3.0) * 1e-9;

Radargram preparedPipeBscan() {
  Radargram rg = io::readGprFile(std::filesystem::path(GPRMAP_REFERENCE_DIR) / "gprmax" /
                                 "bscan_pipe_sand_merged.out")
                     .channels[0];
  TimeZeroOptions tz;
  tz.method = "peak";  // the direct wave's peak, which left the Tx s / c earlier
  tz.offset_ns = kOffset_m / units::kSpeedOfLight_m_per_s * 1e9;
  correctTimeZero(rg, tz);
  removeBackground(rg);
  return rg;
}

/// Largest |value| per trace below the direct wave, and where the overall maximum is.
struct Focus {
  std::vector<float> per_trace;
  std::size_t trace = 0, sample = 0;
};
Focus focus(const Radargram& rg, std::size_t first_sample) {
  Focus f;
  f.per_trace.assign(rg.traces(), 0.0f);
  float best = 0.0f;
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    for (std::size_t s = first_sample; s < rg.samples(); ++s) {
      const float v = std::fabs(rg.at(s, t));
      f.per_trace[t] = std::max(f.per_trace[t], v);
      if (v > best) {
        best = v;
        f.trace = t;
        f.sample = s;
      }
    }
  }
  return f;
}

/// Traces whose per-trace maximum reaches half the overall maximum (full width at half maximum).
int widthTraces(const std::vector<float>& profile) {
  const float peak = *std::max_element(profile.begin(), profile.end());
  return static_cast<int>(
      std::count_if(profile.begin(), profile.end(), [&](float v) { return v >= 0.5f * peak; }));
}

void expectFocused(void (*migrate)(Radargram&, const MigrationOptions&), const char* name) {
  const Radargram before = preparedPipeBscan();
  Radargram after = before;
  envelope(after);  // unmigrated reference width on the envelope as well
  MigrationOptions o;
  o.velocity_m_per_ns = kVelocity_m_per_ns;
  o.trace_spacing_m = kTraceSpacing_m;
  Radargram migrated = before;
  migrate(migrated, o);
  envelope(migrated);
  // Skip the first 1.2 ns (what is left of the direct wave after background removal).
  const auto first = static_cast<std::size_t>(1.2e-9 / before.dt_s());
  const Focus unmigrated = focus(after, first);
  const Focus spot = focus(migrated, first);
  const double x = kFirstMidpoint_m + spot.trace * kTraceSpacing_m;
  const double t = migrated.timeZero_s() + spot.sample * migrated.dt_s();
  const double depth = 0.5 * kVelocity_m_per_ns * 1e9 * t;
  const int w_before = widthTraces(unmigrated.per_trace), w_after = widthTraces(spot.per_trace);
  std::cout << name << ": peak at x " << x << " m, depth " << depth
            << " m below the antenna (pipe top " << kPipeTopBelowAntenna_m << " m); width "
            << w_after << " traces vs " << w_before << " unmigrated\n";
  EXPECT_LE(std::hypot(x - kPipeX_m, depth - kPipeTopBelowAntenna_m), kMaxPeakError_m);
  EXPECT_LE(w_after, kMaxWidthRatio * w_before);
}

TEST(Migration, KirchhoffFocusesThePipe) { expectFocused(kirchhoffMigration, "Kirchhoff"); }

TEST(Migration, StoltFocusesThePipe) { expectFocused(stoltMigration, "Stolt"); }

TEST(Migration, BackProjectionImagePeaksAtThePipe) {
  const Radargram rg = preparedPipeBscan();
  BackProjectionGrid grid;
  grid.x0_m = 0.3 - kFirstMidpoint_m;  // distances along the line from the first trace
  grid.dx_m = 0.005;
  grid.nx = 81;
  grid.z0_m = 0.1;
  grid.dz_m = 0.005;
  grid.nz = 41;
  const Eigen::MatrixXf image = backProjectionImage(rg, kVelocity_m_per_ns, grid, kTraceSpacing_m);
  // The peak of the image's envelope along depth (the wavelet's phase aside).
  Radargram columns(static_cast<std::size_t>(grid.nz), static_cast<std::size_t>(grid.nx), 1e-9);
  for (int c = 0; c < grid.nx; ++c)
    for (int r = 0; r < grid.nz; ++r) columns.at(r, c) = image(r, c);
  envelope(columns);
  std::size_t iz = 0, ix = 0;
  for (std::size_t c = 0; c < columns.traces(); ++c)
    for (std::size_t r = 0; r < columns.samples(); ++r)
      if (columns.at(r, c) > columns.at(iz, ix)) {
        iz = r;
        ix = c;
      }
  const double x = kFirstMidpoint_m + grid.x0_m + ix * grid.dx_m;
  const double z = grid.z0_m + iz * grid.dz_m;
  std::cout << "back-projection peak at x " << x << " m, depth " << z << " m\n";
  EXPECT_LE(std::hypot(x - kPipeX_m, z - kPipeTopBelowAntenna_m), kMaxPeakError_m);
}

}  // namespace
}  // namespace gprmap::proc
