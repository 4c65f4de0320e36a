#pragma once
/// \file
/// A 2D TMz FDTD model as described by a gprMax input file: what `parseGprMaxInput` produces and
/// `FdtdModel` (the discretized grid) consumes. Positions and sizes in metres, times in seconds,
/// conductivities in S/m (electric) and ohm/m (magnetic), as gprMax's commands define them.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/sim/waveform.h"

namespace gprmap::sim {

/// `#material: eps_r sigma mu_r sigma_m name`.
struct MaterialSpec {
  std::string name;
  double eps_r = 1.0;
  double sigma_S_per_m = 0.0;  ///< electric conductivity (infinity for pec)
  double mu_r = 1.0;
  double sigma_m_ohm_per_m = 0.0;  ///< magnetic loss
  bool averagable = true;          ///< false for pec: never dielectric-smoothed
};

/// `#hertzian_dipole: z x y z waveform [start stop]` (only z polarisation exists in 2D TMz).
struct SourceSpec {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  std::string waveform_id;
  double start_s = 0.0;
  std::optional<double> stop_s;  ///< unset: until the end of the time window
  double amplitude = 1.0;        ///< scale of the waveform (programmatic models; gprMax input: 1)
  int line = 0;                  ///< line in the input file, for messages
};

/// `#rx: x y z [id outputs...]`.
struct ReceiverSpec {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  std::string id;                    ///< empty: gprMax's default name Rx(i,j,k)
  std::vector<std::string> outputs;  ///< empty: Ez, Hx, Hy
  int line = 0;
};

/// `#box` and `#cylinder` in the order they appear (later objects overwrite earlier ones).
struct GeometrySpec {
  enum class Kind { kBox, kCylinder };
  Kind kind = Kind::kBox;
  Eigen::Vector3d p1_m = Eigen::Vector3d::Zero();  ///< box lower corner / first face centre
  Eigen::Vector3d p2_m = Eigen::Vector3d::Zero();  ///< box upper corner / second face centre
  double radius_m = 0.0;                           ///< cylinders only
  std::string material;
  bool averaging = true;  ///< the optional dielectric-smoothing flag (y/n), default y
  int line = 0;
};

/// Everything one input file says.
struct ModelSpec {
  std::string source_path;  ///< file it was read from ("<text>" for in-memory input)
  std::string title;
  Eigen::Vector3d domain_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d spacing_m = Eigen::Vector3d::Zero();  ///< dx, dy, dz
  /// `#time_window` as seconds, or as a number of iterations when given as an integer.
  std::optional<double> time_window_s;
  std::optional<long> time_window_iterations;
  std::vector<MaterialSpec> materials;  ///< user materials in definition order (no builtins)
  std::vector<Waveform> waveforms;
  std::vector<SourceSpec> sources;
  std::vector<ReceiverSpec> receivers;
  Eigen::Vector3d src_steps_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rx_steps_m = Eigen::Vector3d::Zero();
  std::vector<GeometrySpec> geometry;
  /// PML thickness in cells: x0, y0, z0, xmax, ymax, zmax (gprMax's order); default 10 each.
  std::array<int, 6> pml_cells{10, 10, 10, 10, 10, 10};
};

}  // namespace gprmap::sim
