#include "gprmap/sim/ground_truth.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "gprmap/core/classes.h"
#include "gprmap/core/units.h"
#include "gprmap/sim/fdtd_model.h"

namespace gprmap::sim {
namespace {

struct Cell {
  double x, y;  // model coordinates of the cell centre
};

/// Boundary cells of object `k` in the line plane (cells of k with a neighbour that is not k).
std::vector<Cell> boundary(const LineModel& lm, int k) {
  std::vector<Cell> out;
  const int nx = lm.cells.nx, ny = lm.cells.ny;
  auto obj = [&](int i, int j) { return lm.object_of_cell[static_cast<std::size_t>(i) * ny + j]; };
  for (int i = 1; i + 1 < nx; ++i) {
    for (int j = 1; j + 1 < ny; ++j) {
      if (obj(i, j) != k) continue;
      if (obj(i - 1, j) != k || obj(i + 1, j) != k || obj(i, j - 1) != k || obj(i, j + 1) != k) {
        out.push_back({(i + 0.5) * lm.cell_m, (j + 0.5) * lm.cell_m});
      }
    }
  }
  return out;
}

struct PathTime {
  double time_s = std::numeric_limits<double>::infinity();
  double soil_path_m = 0.0, total_path_m = 0.0;
  Cell point{0, 0};
};

/// Half-width of the square over which the soil's index is averaged for the rays, in wavelengths
/// in the soil at the centre frequency: the waves average the permittivity over about their first
/// Fresnel zone, not along a line. Chosen on training scenes 0-11 and the seed-111 scenes
/// (models/parnet.md, "Labels in heterogeneous soils").
constexpr double kIndexSmoothingWavelengths = 1.0;

/// A reflection's earliest times: the traces around the minimum whose time lies within
/// `tolerance_s` of it, its ends interpolated to where the curve crosses that level.
struct ApexRun {
  double middle = 0.0;  ///< fractional trace midway between the ends: the apex
  bool inside = true;   ///< false where the run reaches the line's first or last trace
};

/// Times within a twentieth of a period of the earliest one are one time to a detector (it picks
/// a reflection to about a tenth of a period), so the apex is the middle of that run: the vertex
/// of a hyperbola, the middle of a flat reflector's top (where the minimum alone would be any of
/// its traces).
constexpr double kApexTolerancePeriods = 0.05;

/// The trace of the shortest time.
int earliestTrace(const std::vector<PathTime>& per_trace) {
  return static_cast<int>(
      std::min_element(per_trace.begin(), per_trace.end(),
                       [](const PathTime& a, const PathTime& b) { return a.time_s < b.time_s; }) -
      per_trace.begin());
}

ApexRun earliestRun(const std::vector<PathTime>& per_trace, int apex, double tolerance_s) {
  const int n = static_cast<int>(per_trace.size());
  const double level = per_trace[static_cast<std::size_t>(apex)].time_s + tolerance_s;
  const auto time = [&](int t) { return per_trace[static_cast<std::size_t>(t)].time_s; };
  int lo = apex, hi = apex;
  while (lo > 0 && time(lo - 1) <= level) --lo;
  while (hi + 1 < n && time(hi + 1) <= level) ++hi;
  ApexRun run;
  run.inside = lo > 0 && hi + 1 < n;
  if (!run.inside) {
    run.middle = 0.5 * (lo + hi);
    return run;
  }
  // Where the curve crosses the level between the run's end and the next trace out.
  const double left = lo - (level - time(lo)) / (time(lo - 1) - time(lo));
  const double right = hi + (level - time(hi)) / (time(hi + 1) - time(hi));
  run.middle = 0.5 * (left + right);
  return run;
}

/// The soil's refractive index sqrt(eps_r) at every cell (CellGrid layout), averaged over the soil
/// cells of the square of half-width `half_cells` around it; NaN where the cell is not soil (air,
/// an object). A wave does not see structure much finer than its wavelength.
std::vector<float> smoothedSoilIndex(const LineModel& lm, int half_cells) {
  const int nx = lm.cells.nx, ny = lm.cells.ny;
  const auto soil = [&](std::size_t idx) {
    return lm.object_of_cell[idx] < 0 && lm.cells.eps_r[idx] > 1.0f;
  };
  // Summed-area tables of the index and of the soil cells, (nx + 1) x (ny + 1).
  std::vector<double> sum(static_cast<std::size_t>(nx + 1) * (ny + 1), 0.0);
  std::vector<double> count(sum.size(), 0.0);
  const auto at = [&](int i, int j) { return static_cast<std::size_t>(i) * (ny + 1) + j; };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const std::size_t idx = static_cast<std::size_t>(i) * ny + j;
      const bool is_soil = soil(idx);
      sum[at(i + 1, j + 1)] = (is_soil ? std::sqrt(double(lm.cells.eps_r[idx])) : 0.0) +
                              sum[at(i, j + 1)] + sum[at(i + 1, j)] - sum[at(i, j)];
      count[at(i + 1, j + 1)] =
          (is_soil ? 1.0 : 0.0) + count[at(i, j + 1)] + count[at(i + 1, j)] - count[at(i, j)];
    }
  std::vector<float> out(static_cast<std::size_t>(nx) * ny,
                         std::numeric_limits<float>::quiet_NaN());
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const std::size_t idx = static_cast<std::size_t>(i) * ny + j;
      if (!soil(idx)) continue;
      const int i0 = std::max(0, i - half_cells), i1 = std::min(nx, i + half_cells + 1);
      const int j0 = std::max(0, j - half_cells), j1 = std::min(ny, j + half_cells + 1);
      const double s = sum[at(i1, j1)] - sum[at(i0, j1)] - sum[at(i1, j0)] + sum[at(i0, j0)];
      const double n =
          count[at(i1, j1)] - count[at(i0, j1)] - count[at(i1, j0)] + count[at(i0, j0)];
      out[idx] = static_cast<float>(s / n);
    }
  return out;
}

/// The mean of `index` (smoothedSoilIndex) along the straight ray from (x0, y0) to (x1, y1)
/// (model coordinates; the ray's soil part starts at height `y_ground`), sampled every cell
/// through soil cells; `fallback` where the ray crosses none.
double rayIndex(const LineModel& lm, const std::vector<float>& index, double x0, double y0,
                double x1, double y1, double y_ground, double fallback) {
  const double d = lm.cell_m;
  const int nx = lm.cells.nx, ny = lm.cells.ny;
  const double s0 =
      y0 > y_ground && y0 != y1 ? std::clamp((y0 - y_ground) / (y0 - y1), 0.0, 1.0) : 0.0;
  const double length = std::hypot(x1 - x0, y1 - y0) * (1.0 - s0);
  const int samples = std::max(1, static_cast<int>(std::ceil(length / d)));
  double sum = 0.0;
  int count = 0;
  for (int k = 0; k < samples; ++k) {
    const double s = s0 + (1.0 - s0) * (k + 0.5) / samples;
    const int i = static_cast<int>(std::floor((x0 + s * (x1 - x0)) / d));
    const int j = static_cast<int>(std::floor((y0 + s * (y1 - y0)) / d));
    if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
    const float n = index[static_cast<std::size_t>(i) * ny + j];
    if (std::isnan(n)) continue;
    sum += n;
    ++count;
  }
  return count ? sum / count : fallback;
}

}  // namespace

std::vector<HyperbolaTruth> lineGroundTruth(const Scene& scene, const LineModel& lm,
                                            double window_ns) {
  std::vector<HyperbolaTruth> out;
  const double c = units::kSpeedOfLight_m_per_s;
  const double d = lm.cell_m;
  // Antenna nodes exactly as FdtdModel places them.
  const long tx0 = roundHalfDown(lm.spec.sources[0].position_m.x() / d);
  const long rx0 = roundHalfDown(lm.spec.receivers[0].position_m.x() / d);
  const long step = roundHalfDown(lm.spec.src_steps_m.x() / d);
  const double y_antenna = roundHalfDown(lm.spec.sources[0].position_m.y() / d) * d;
  const int ny = lm.cells.ny;
  const double frequency_hz = lm.spec.waveforms.at(0).frequency_hz;
  const double wavelength_m = c / (frequency_hz * std::sqrt(scene.soil.medium.eps_r));
  const std::vector<float> soil_index = smoothedSoilIndex(
      lm, static_cast<int>(std::lround(kIndexSmoothingWavelengths * wavelength_m / d)));

  for (int k = 0; k < static_cast<int>(scene.objects.size()); ++k) {
    const std::vector<Cell> cells = boundary(lm, k);
    if (cells.empty()) continue;
    // The soil's slowness averaged over the column above the object's top.
    const Cell top = *std::max_element(cells.begin(), cells.end(),
                                       [](const Cell& a, const Cell& b) { return a.y < b.y; });
    const int ci = static_cast<int>(top.x / d);
    double slowness = 0.0, sigma = 0.0;
    int count = 0;
    for (int j = static_cast<int>(top.y / d) + 1; j < ny; ++j) {
      const std::size_t idx = static_cast<std::size_t>(ci) * ny + j;
      if (lm.object_of_cell[idx] >= 0 || lm.cells.eps_r[idx] <= 1.0f) {
        if (lm.cells.eps_r[idx] <= 1.0f) break;  // reached the air
        continue;
      }
      slowness += std::sqrt(lm.cells.eps_r[idx]);
      sigma += lm.cells.sigma_S_per_m[idx];
      ++count;
    }
    const double n_soil = count ? slowness / count : std::sqrt(scene.soil.medium.eps_r);
    const double sigma_soil = count ? sigma / count : scene.soil.medium.sigma_S_per_m;
    const double v = c / n_soil;
    const double alpha = 0.5 * sigma_soil * units::kZ0_ohm / n_soil;  // low-loss attenuation [Np/m]

    std::vector<PathTime> per_trace(static_cast<std::size_t>(lm.traces));
    // The same at the soil's velocity over the column above the top alone: where the object is
    // (its reflection point at that apex, apex_point_m), apart from what the field does to times.
    std::vector<PathTime> per_trace_column(per_trace.size());
    for (int t = 0; t < lm.traces; ++t) {
      const double xa = (tx0 + t * step) * d, xb = (rx0 + t * step) * d;
      const Eigen::Vector3d mid = lm.scenePoint(0.5 * (xa + xb), 0);
      const double y_ground = lm.y_ground_m + scene.groundHeight_m(mid.x(), mid.y());
      PathTime best, best_column;
      for (const Cell& p : cells) {
        double time = 0.0, time_column = 0.0, soil = 0.0, total = 0.0;
        for (const double xant : {xa, xb}) {
          const double len = std::hypot(p.x - xant, p.y - y_antenna);
          const double air_fraction =
              std::clamp((y_antenna - y_ground) / std::max(1e-9, y_antenna - p.y), 0.0, 1.0);
          const double n_ray =
              rayIndex(lm, soil_index, xant, y_antenna, p.x, p.y, y_ground, n_soil);
          time += len * air_fraction / c + len * (1.0 - air_fraction) * n_ray / c;
          time_column += len * air_fraction / c + len * (1.0 - air_fraction) / v;
          soil += len * (1.0 - air_fraction);
          total += len;
        }
        if (time < best.time_s) best = {time, soil, total, p};
        if (time_column < best_column.time_s) best_column = {time_column, soil, total, p};
      }
      per_trace[static_cast<std::size_t>(t)] = best;
      per_trace_column[static_cast<std::size_t>(t)] = best_column;
    }
    const int apex = earliestTrace(per_trace);
    const PathTime& earliest = per_trace[static_cast<std::size_t>(apex)];
    if (earliest.time_s * 1e9 > window_ns) continue;  // the reflection never enters the window
    HyperbolaTruth h;
    h.object = k;
    h.object_id = scene.objects[static_cast<std::size_t>(k)].id;
    h.class_id = scene.objects[static_cast<std::size_t>(k)].class_id;
    h.velocity_m_per_ns = v * 1e-9;
    h.apex_time_ns = earliest.time_s * 1e9;
    const ApexRun run = earliestRun(per_trace, apex, kApexTolerancePeriods / frequency_hz);
    h.apex_trace = run.middle;
    h.apex_in_line = run.inside;
    const ApexRun column_run = earliestRun(per_trace_column, earliestTrace(per_trace_column),
                                           kApexTolerancePeriods / frequency_hz);
    h.object_trace = column_run.middle;
    const Cell& apex_cell =
        per_trace_column[static_cast<std::size_t>(std::lround(column_run.middle))].point;
    h.apex_point_m = lm.scenePoint(apex_cell.x, apex_cell.y);
    auto amplitude = [&](const PathTime& p) {
      return std::exp(-alpha * p.soil_path_m) / std::sqrt(p.total_path_m);
    };
    const double a_apex = amplitude(earliest);
    auto visible = [&](int t) {
      const PathTime& p = per_trace[static_cast<std::size_t>(t)];
      return p.time_s * 1e9 <= window_ns && amplitude(p) >= kEndAmplitude * a_apex;
    };
    int left = apex, right = apex;
    while (left > 0 && visible(left - 1)) --left;
    while (right + 1 < lm.traces && visible(right + 1)) ++right;
    h.left_trace = left;
    h.left_time_ns = per_trace[static_cast<std::size_t>(left)].time_s * 1e9;
    h.right_trace = right;
    h.right_time_ns = per_trace[static_cast<std::size_t>(right)].time_s * 1e9;
    h.box_trace_min = left;
    h.box_trace_max = right;
    h.box_time_min_ns = h.apex_time_ns;
    h.box_time_max_ns = std::max(h.left_time_ns, h.right_time_ns);
    for (const PathTime& p : per_trace) h.curve_time_ns.push_back(p.time_s * 1e9);
    out.push_back(h);
  }
  return out;
}

nlohmann::json toJson(const std::vector<HyperbolaTruth>& truth) {
  nlohmann::json list = nlohmann::json::array();
  for (const HyperbolaTruth& h : truth) {
    list.push_back(
        {{"object", h.object_id},
         {"class", className(h.class_id)},
         {"apex", {{"trace", h.apex_trace}, {"time_ns", h.apex_time_ns}}},
         {"left", {{"trace", h.left_trace}, {"time_ns", h.left_time_ns}}},
         {"right", {{"trace", h.right_trace}, {"time_ns", h.right_time_ns}}},
         {"box",
          {{"trace_min", h.box_trace_min},
           {"trace_max", h.box_trace_max},
           {"time_min_ns", h.box_time_min_ns},
           {"time_max_ns", h.box_time_max_ns}}},
         {"curve",
          [&] {
            nlohmann::json c = nlohmann::json::array();
            for (int t = static_cast<int>(h.left_trace); t <= static_cast<int>(h.right_trace);
                 ++t) {
              c.push_back({t, h.curve_time_ns[static_cast<std::size_t>(t)]});
            }
            return c;
          }()},
         {"apex_in_line", h.apex_in_line},
         {"velocity_m_per_ns", h.velocity_m_per_ns},
         {"object_trace", h.object_trace},
         {"apex_point_m", {h.apex_point_m.x(), h.apex_point_m.y(), h.apex_point_m.z()}}});
  }
  return list;
}

std::vector<io::LabelledPoint> objectSurfacePoints(const Scene& scene, double spacing) {
  std::vector<io::LabelledPoint> out;
  const double pi = units::kPi;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const SceneObject& o = scene.objects[k];
    auto add = [&](const Eigen::Vector3d& p) {
      out.push_back({p.cast<float>(), static_cast<std::uint8_t>(o.class_id), 1.0f,
                     static_cast<std::int32_t>(k)});
    };
    switch (o.shape) {
      case SceneObject::Shape::kSphere: {  // Fibonacci lattice
        const int n = std::max(
            12, static_cast<int>(4.0 * pi * o.radius_m * o.radius_m / (spacing * spacing)));
        const double golden = pi * (3.0 - std::sqrt(5.0));
        for (int i = 0; i < n; ++i) {
          const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
          add(o.centre_m + o.radius_m * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z));
        }
        break;
      }
      case SceneObject::Shape::kCylinder: {
        const Eigen::Vector3d axis = o.p2_m - o.p1_m;
        const Eigen::Vector3d a = axis.normalized();
        const Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
        const int nl = std::max(2, static_cast<int>(axis.norm() / spacing) + 1);
        const int na = std::max(8, static_cast<int>(2.0 * pi * o.radius_m / spacing));
        for (int i = 0; i < nl; ++i) {
          const Eigen::Vector3d c = o.p1_m + axis * (static_cast<double>(i) / (nl - 1));
          for (int j = 0; j < na; ++j) {
            const double t = 2.0 * pi * j / na;
            add(c + o.radius_m * (std::cos(t) * u + std::sin(t) * v));
          }
        }
        break;
      }
      case SceneObject::Shape::kBox: {
        const double d2r = pi / 180.0;
        const Eigen::Matrix3d rot =
            (Eigen::AngleAxisd(o.yaw_deg * d2r, Eigen::Vector3d::UnitZ()) *
             Eigen::AngleAxisd(o.pitch_deg * d2r, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(o.roll_deg * d2r, Eigen::Vector3d::UnitX()))
                .toRotationMatrix();
        const Eigen::Vector3d h = 0.5 * o.size_m;
        for (int axis = 0; axis < 3; ++axis) {
          const int b = (axis + 1) % 3, c = (axis + 2) % 3;
          const int nb = std::max(2, static_cast<int>(o.size_m[b] / spacing) + 1);
          const int nc = std::max(2, static_cast<int>(o.size_m[c] / spacing) + 1);
          for (double side : {-1.0, 1.0}) {
            for (int i = 0; i < nb; ++i) {
              for (int j = 0; j < nc; ++j) {
                Eigen::Vector3d local;
                local[axis] = side * h[axis];
                local[b] = -h[b] + o.size_m[b] * i / (nb - 1);
                local[c] = -h[c] + o.size_m[c] * j / (nc - 1);
                add(o.centre_m + rot * local);
              }
            }
          }
        }
        break;
      }
    }
  }
  return out;
}

}  // namespace gprmap::sim
