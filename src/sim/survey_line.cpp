#include "gprmap/sim/survey_line.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gprmap/core/error.h"
#include "gprmap/core/options.h"
#include "gprmap/core/parallel.h"
#include "gprmap/core/units.h"

namespace gprmap::sim {
namespace {

constexpr double kHighestFrequencyFactor = 2.8;  // Ricker content counted as significant
constexpr int kCellsPerWavelength = 10;
constexpr int kClearanceCells = 15;  // between the PML and the antennas or the scene bottom

/// Largest eps_r of the soil along the line's plane (coarse scan), to size the cells. Objects are
/// left out: a water-filled pipe would otherwise shrink the cells of the whole line tenfold; the
/// inside of such small, slow objects is resolved more coarsely, as in common GPR practice.
double maxEpsOnLine(const Scene& scene, const LineSpec& line) {
  double eps = 1.0;
  const Eigen::Vector2d d = line.end_m - line.start_m;
  for (int a = 0; a <= 40; ++a) {
    const Eigen::Vector2d xy = line.start_m + d * (a / 40.0);
    for (int b = 0; b <= 40; ++b) {
      const double z = -scene.extent_m.z() * b / 40.0;
      const PointMaterial m = scene.materialAt({xy.x(), xy.y(), z});
      if (m.object < 0) eps = std::max(eps, m.medium.eps_r);
    }
  }
  return eps;
}

}  // namespace

void AntennaSpec::validate() const {
  options::requireInRange("antenna", "frequency_mhz", frequency_hz * 1e-6, 10.0, 10000.0);
  options::requireInRange("antenna", "offset_m", offset_m, 0.0, 5.0);
  options::requireInRange("antenna", "height_m", height_m, 0.0, 2.0);
}

void LineModelOptions::validate() const {
  options::requireInRange("plan", "time_window_ns", time_window_s * 1e9, 1.0, 1000.0);
  options::requireNonNegative("plan", "cell_m", cell_m);
  options::requireInRange("plan", "pml_cells", pml_cells, 0, 50);
}

int LineSpec::traces() const {
  return static_cast<int>(std::floor((end_m - start_m).norm() / trace_spacing_m + 1e-9)) + 1;
}

void LineSpec::validate(const Scene& scene) const {
  options::requirePositive("line", "trace_spacing_m", trace_spacing_m);
  for (const Eigen::Vector2d& p : {start_m, end_m}) {
    if (p.x() < -1e-9 || p.y() < -1e-9 || p.x() > scene.extent_m.x() + 1e-9 ||
        p.y() > scene.extent_m.y() + 1e-9) {
      throw ConfigError(fmt::format(
          "line from ({}, {}) to ({}, {}) m leaves the scene's extent (0..{}, 0..{})", start_m.x(),
          start_m.y(), end_m.x(), end_m.y(), scene.extent_m.x(), scene.extent_m.y()));
    }
  }
  if ((end_m - start_m).norm() < trace_spacing_m) {
    throw ConfigError(
        fmt::format("line from ({}, {}) to ({}, {}) m is shorter than one trace spacing",
                    start_m.x(), start_m.y(), end_m.x(), end_m.y()));
  }
}

Eigen::Vector3d LineModel::scenePoint(double model_x, double model_y) const {
  const Eigen::Vector2d xy = origin_m + direction * (model_x - u_offset_m);
  return {xy.x(), xy.y(), model_y - y_ground_m};
}

LineModel buildLineModel(const Scene& scene, const LineSpec& line, const AntennaSpec& antenna,
                         const LineModelOptions& options) {
  antenna.validate();
  options.validate();
  line.validate(scene);
  LineModel lm;
  lm.traces = line.traces();
  lm.trace_spacing_m = line.trace_spacing_m;
  lm.origin_m = line.start_m;
  lm.direction = (line.end_m - line.start_m).normalized();
  double cell = options.cell_m;
  if (cell == 0.0) {
    const double lambda =
        units::kSpeedOfLight_m_per_s /
        (kHighestFrequencyFactor * antenna.frequency_hz * std::sqrt(maxEpsOnLine(scene, line)));
    cell = lambda / kCellsPerWavelength;
  }
  // A whole number of cells per trace step, so that the traces are exactly trace_spacing_m apart.
  cell = line.trace_spacing_m / std::ceil(line.trace_spacing_m / cell - 1e-9);
  lm.cell_m = cell;
  const double length = (line.end_m - line.start_m).norm();
  double ground_max = -1e9;
  for (int t = 0; t <= 200; ++t) {
    const Eigen::Vector2d xy = line.start_m + (line.end_m - line.start_m) * (t / 200.0);
    ground_max = std::max(ground_max, scene.groundHeight_m(xy.x(), xy.y()));
  }
  lm.antenna_z_m = ground_max + antenna.height_m;
  const double margin = (options.pml_cells + kClearanceCells) * cell;
  lm.u_offset_m = margin + 0.5 * antenna.offset_m;
  lm.y_ground_m = scene.extent_m.z() + margin;
  const double width = length + 2.0 * lm.u_offset_m;
  const double height = lm.y_ground_m + lm.antenna_z_m + margin;

  ModelSpec& s = lm.spec;
  s.source_path = "scene line";
  s.title = fmt::format("{}: line ({:.3g}, {:.3g}) to ({:.3g}, {:.3g}) m", scene.name,
                        line.start_m.x(), line.start_m.y(), line.end_m.x(), line.end_m.y());
  const int nx = static_cast<int>(std::ceil(width / cell)),
            ny = static_cast<int>(std::ceil(height / cell));
  s.domain_m = {nx * cell, ny * cell, cell};
  s.spacing_m = {cell, cell, cell};
  s.time_window_s = options.time_window_s;
  s.waveforms.push_back({"pulse", WaveformType::kRicker, 1.0, antenna.frequency_hz});
  const double y_antenna = lm.y_ground_m + lm.antenna_z_m;
  SourceSpec tx;
  tx.position_m = {lm.u_offset_m - 0.5 * antenna.offset_m, y_antenna, 0.0};
  tx.waveform_id = "pulse";
  s.sources.push_back(tx);
  s.receivers.push_back({{lm.u_offset_m + 0.5 * antenna.offset_m, y_antenna, 0.0}, "", {}, 0});
  s.src_steps_m = {line.trace_spacing_m, 0.0, 0.0};
  s.rx_steps_m = {line.trace_spacing_m, 0.0, 0.0};
  s.pml_cells = {options.pml_cells, options.pml_cells, 0, options.pml_cells, options.pml_cells, 0};

  CellGrid& c = lm.cells;
  c.nx = nx;
  c.ny = ny;
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  c.eps_r.assign(n, 1.0f);
  c.sigma_S_per_m.assign(n, 0.0f);
  c.pec.assign(n, 0);
  lm.object_of_cell.assign(n, -1);
  parallelFor(nx, 0, [&](int i) {
    for (int j = 0; j < ny; ++j) {
      const PointMaterial m = lm.scenePointMaterial(scene, (i + 0.5) * cell, (j + 0.5) * cell);
      const std::size_t k = static_cast<std::size_t>(i) * ny + j;
      c.eps_r[k] = static_cast<float>(m.medium.eps_r);
      c.sigma_S_per_m[k] = static_cast<float>(m.medium.sigma_S_per_m);
      c.pec[k] = m.medium.pec ? 1 : 0;
      lm.object_of_cell[k] = static_cast<std::int16_t>(m.object);
    }
  });
  return lm;
}

LineModel explodingReflectorModel(const LineModel& full) {
  constexpr double kMinReflection = 1e-3;  // weaker interfaces are left out
  constexpr double kVelocityFactor = 2.0;  // half the velocity: eps_r x 4
  LineModel erm = full;
  const CellGrid& c = full.cells;
  const int nx = c.nx, ny = c.ny;
  const double d = full.cell_m;
  const int pml = full.spec.pml_cells[0];
  ModelSpec& s = erm.spec;
  s.sources.clear();
  s.receivers.clear();
  s.src_steps_m.setZero();
  s.rx_steps_m.setZero();
  auto index = [&](int i, int j) { return static_cast<std::size_t>(i) * ny + j; };
  for (int i = pml + 2; i < nx - pml - 2; ++i) {
    for (int j = pml + 2; j + 1 < ny - pml - 2; ++j) {
      const std::size_t here = index(i, j), above = index(i, j + 1);
      if (c.eps_r[above] <= 1.0f && !c.pec[above]) continue;  // the ground surface: the direct wave
      if (c.pec[here] && c.pec[above]) continue;
      double r = 0.0;
      if (c.pec[here]) {
        r = -1.0;
      } else if (!c.pec[above]) {
        const double n1 = std::sqrt(c.eps_r[above]), n2 = std::sqrt(c.eps_r[here]);
        r = (n1 - n2) / (n1 + n2);
      }
      if (std::fabs(r) < kMinReflection) continue;
      SourceSpec src;
      // On the interface; one node higher above metal, whose own edges carry no field.
      src.position_m = {(i + 0.5) * d, (j + (c.pec[here] ? 2 : 1)) * d, 0.0};
      src.waveform_id = "pulse";
      src.amplitude = r;
      s.sources.push_back(src);
    }
  }
  if (s.sources.empty()) {  // nothing reflects: keep one silent source so that the model is valid
    SourceSpec src;
    src.position_m = full.spec.sources[0].position_m;
    src.waveform_id = "pulse";
    src.amplitude = 0.0;
    s.sources.push_back(src);
  }
  const double y = full.spec.receivers[0].position_m.y();
  for (int t = 0; t < full.traces; ++t) {
    const double mid = full.u_offset_m + t * full.trace_spacing_m;
    s.receivers.push_back({{mid, y, 0.0}, fmt::format("trace{}", t), {}, 0});
  }
  const float scale = static_cast<float>(kVelocityFactor * kVelocityFactor);
  for (std::size_t k = 0; k < erm.cells.eps_r.size(); ++k) {
    erm.cells.eps_r[k] *= scale;
    erm.cells.sigma_S_per_m[k] *= scale;
  }
  return erm;
}

}  // namespace gprmap::sim
