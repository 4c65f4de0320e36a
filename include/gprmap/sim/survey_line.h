#pragma once
/// \file
/// One survey line through a 3D scene as a 2D TMz model (2.5D): the vertical plane along the line
/// is sampled cell by cell from Scene::materialAt, the antennas move along it at a fixed height
/// above the highest ground point of the line, one trace per position.
///
/// Model plane: u along the line (u = 0 at the line's start), y up (y = 0 at the bottom of the
/// model), margins of PML plus clearance on every side. The cell size defaults to a tenth of the
/// shortest wavelength in the soil (at 2.8 times the Ricker centre frequency, the highest
/// frequency gprMax's dispersion analysis counts as significant), reduced so that a whole number
/// of cells makes one trace step.

#include <Eigen/Core>

#include "gprmap/sim/fdtd_model.h"
#include "gprmap/sim/model_spec.h"
#include "gprmap/sim/scene.h"

namespace gprmap::sim {

struct AntennaSpec {
  double frequency_hz = 800e6;  ///< Ricker centre frequency
  double offset_m = 0.05;       ///< Tx-Rx separation along the line (Tx behind, Rx ahead)
  double height_m = 0.02;       ///< above the ground surface
  void validate() const;
};

struct LineSpec {
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();  ///< scene x, y
  Eigen::Vector2d end_m = Eigen::Vector2d::Zero();
  double trace_spacing_m = 0.02;
  void validate(const Scene& scene) const;
  /// Traces along the line: floor(length / spacing) + 1.
  int traces() const;
};

struct LineModelOptions {
  double time_window_s = 20e-9;
  double cell_m = 0.0;  ///< 0 = automatic (lambda_min / 10); always made to divide the trace step
  int pml_cells = 10;
  void validate() const;
};

/// The 2D model of a line, ready for FdtdModel::build(spec, traces, cells).
struct LineModel {
  ModelSpec spec;
  CellGrid cells;
  /// Index into Scene::objects of every cell, -1 for soil and air (CellGrid layout).
  std::vector<std::int16_t> object_of_cell;
  int traces = 0;
  double cell_m = 0.0;
  double u_offset_m = 0.0;   ///< model x of the line's start (u = 0)
  double y_ground_m = 0.0;   ///< model y of scene z = 0
  double antenna_z_m = 0.0;  ///< scene z of the antennas
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero(), direction = Eigen::Vector2d::UnitX();

  /// Scene-frame point of model coordinates (x along the plane, y up).
  Eigen::Vector3d scenePoint(double model_x, double model_y) const;
  /// What the scene holds at model coordinates (x, y).
  PointMaterial scenePointMaterial(const Scene& scene, double model_x, double model_y) const {
    return scene.materialAt(scenePoint(model_x, model_y));
  }
  double trace_spacing_m = 0.0;
};

/// Samples the scene on the line's plane. Throws ConfigError for a line outside the scene or
/// impossible options.
LineModel buildLineModel(const Scene& scene, const LineSpec& line, const AntennaSpec& antenna,
                         const LineModelOptions& options);

/// Fast mode: the exploding-reflector model of a line, one FDTD run for all traces. Every
/// interface below the ground surface (object surfaces, layer boundaries, the soil's
/// heterogeneity) becomes a line source firing the Ricker pulse at time zero with the
/// normal-incidence reflection coefficient (n_above - n_here) / (n_above + n_here) as amplitude
/// (-1 for metal), in a medium of half the velocity (eps_r and sigma times 4, which keeps the
/// two-way attenuation); one receiver per trace at the Tx-Rx midpoint records the zero-offset
/// section. No direct wave, no multiples, no antenna offset, amplitudes only relative: a
/// kinematically right and much cheaper B-scan. Interfaces reflecting less than 1e-3 are left out:
/// in a soil of small heterogeneity (a few per cent) only isolated spots of the field pass, which
/// then draw weak point-like diffractions (models/parnet.md, "Near-homogeneous soils"). `full` is
/// the line's per-trace model (for the geometry); the result has one trace and `traces` receivers.
LineModel explodingReflectorModel(const LineModel& full);

}  // namespace gprmap::sim
