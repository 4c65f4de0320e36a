#pragma once
/// \file
/// `FdtdModel`: a ModelSpec discretized on a 2D TMz Yee grid with gprMax's conventions, ready for
/// FdtdSolver. Built once and shared read-only by every solver thread of a B-scan.
///
/// Conventions (those of gprMax 3.1, so results agree with it):
/// - cells nx = round(domain_x / dx) etc. (round half down); 2D means nz == 1, else ConfigError;
/// - dt at the 2D Courant limit 1 / (c sqrt(1/dx^2 + 1/dy^2)); iterations = ceil(tw / dt) + 1;
/// - sources and receivers on the node round(position / dx); B-scan trace n adds n * steps;
/// - `#box` fills cells [round(x1/dx), round(x2/dx)); `#cylinder` fills cells whose centre lies
///   within the radius of the (grid-snapped) axis;
/// - dielectric smoothing: an Ez edge that touches no rigid (non-smoothed) cell takes the mean
///   eps_r, sigma, mu_r, sigma* of its four cells; Hx/Hy faces the mean of their two cells;
/// - PML: gprMax's HORIPML of order 1 inside the domain, sigma graded with the 4th power of depth
///   into the layer, sigma_max = 0.8 (m + 1) / (z0 d sqrt(eps_r mu_r)) from the materials of the
///   first slab's inner face column (as gprMax does), kappa = 1, alpha = 0.
/// Field arrays are (nx + 1) x (ny + 1), index i * (ny + 1) + j.

#include <cstdint>
#include <string>
#include <vector>

#include "gprmap/sim/model_spec.h"

namespace gprmap::sim {

/// A material after gprMax's processing (builtins first, smoothed averages last).
struct GridMaterial {
  std::string name;
  double eps_r = 1.0;
  double sigma_S_per_m = 0.0;
  double mu_r = 1.0;
  double sigma_m_ohm_per_m = 0.0;
  bool pec = false;
  bool averaged = false;  ///< created by dielectric smoothing
};

/// One PML slab and its update coefficients, indexed by the absolute grid index along the slab's
/// normal (so that update loops run forwards over contiguous memory).
struct PmlSlab {
  enum class Side { kX0, kY0, kXMax, kYMax };
  Side side = Side::kX0;
  int thickness = 0;
  /// Node range [e_first, e_last] of corrected Ez along the normal, and face range
  /// [h_first, h_last] of corrected Hy (x slabs) or Hx (y slabs).
  int e_first = 0, e_last = -1, h_first = 0, h_last = -1;
  /// Coefficients per corrected Ez node / H face, index (n - e_first) resp. (n - h_first):
  /// RA - 1, RB, RE, RF of gprMax's recursive-integration PML.
  std::vector<float> e_ra1, e_rb, e_re, e_rf;
  std::vector<float> h_ra1, h_rb, h_re, h_rf;
  bool isX() const { return side == Side::kX0 || side == Side::kXMax; }
};

/// A 2D model given cell by cell, as slices of 3D scenes are (rather than by gprMax's geometry
/// commands). Cell (i, j) spans [i dx, (i+1) dx] x [j dy, (j+1) dy]; index i * ny + j. Every Ez
/// edge takes the mean eps_r and sigma of its four cells (dielectric smoothing everywhere), or is
/// PEC when any of them is.
struct CellGrid {
  int nx = 0, ny = 0;
  std::vector<float> eps_r;
  std::vector<float> sigma_S_per_m;
  std::vector<std::uint8_t> pec;
};

/// Grid node of a source or receiver for one trace.
struct GridPoint {
  int i = 0, j = 0;
};

class FdtdModel {
 public:
  /// Discretizes `spec` for `traces` B-scan runs (1 = A-scan). Throws ConfigError naming the input
  /// file and line for a 3D domain, positions outside the domain (including stepped ones), a time
  /// window too short for the source, or geometry that does not fit the grid.
  static FdtdModel build(const ModelSpec& spec, int traces);
  /// The same for a model given cell by cell: `spec` supplies the domain (which must be
  /// cells.nx x cells.ny cells), time window, waveforms, sources, receivers, steps and PML and
  /// has no geometry. Throws ConfigError as build() does, or when the grid does not match.
  static FdtdModel build(const ModelSpec& spec, int traces, const CellGrid& cells);

  const ModelSpec& spec() const { return spec_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  /// Stride of the second index in field arrays: ny + 1.
  int stride() const { return ny_ + 1; }
  std::size_t fieldSize() const { return static_cast<std::size_t>(nx_ + 1) * (ny_ + 1); }
  double dx() const { return dx_; }
  double dy() const { return dy_; }
  double dz() const { return dz_; }
  double dt_s() const { return dt_; }
  int iterations() const { return iterations_; }
  double timeWindow_s() const { return time_window_s_; }
  int traces() const { return traces_; }

  const std::vector<GridMaterial>& materials() const { return materials_; }
  /// Material index of each Ez edge / Hx / Hy face (field-array layout); for a model built from a
  /// CellGrid every entry is free space, the cells' own values being in the coefficients.
  const std::vector<std::uint32_t>& ezMaterial() const { return id_ez_; }

  // Update coefficients per field-array entry, float32 as gprMax computes.
  const std::vector<float>& ezCa() const { return ez_ca_; }
  const std::vector<float>& ezCb() const { return ez_cb_; }  ///< 1/EA (gprMax's srce)
  const std::vector<float>& hxDa() const { return hx_da_; }
  const std::vector<float>& hxDb() const { return hx_db_; }  ///< 1/HA (gprMax's srcm)
  const std::vector<float>& hyDa() const { return hy_da_; }
  const std::vector<float>& hyDb() const { return hy_db_; }
  /// True when every H face has the same coefficients (no magnetic materials): the solver then
  /// uses scalars instead of tables.
  bool uniformH() const { return uniform_h_; }

  const std::vector<PmlSlab>& pmlSlabs() const { return pml_; }

  /// Node of source `s` / receiver `r` in trace `trace` (0-based).
  GridPoint sourceNode(std::size_t s, int trace) const;
  GridPoint receiverNode(std::size_t r, int trace) const;
  /// Steps per trace in cells.
  GridPoint sourceStep() const { return src_step_; }
  GridPoint receiverStep() const { return rx_step_; }
  /// Current-source term per iteration for source `s`: waveform(n dt - start) where the source is
  /// on, else 0; float32 as in gprMax. Sources with the same waveform and timing share one signal.
  const std::vector<float>& sourceSignal(std::size_t s) const {
    return source_signal_[source_signal_index_[s]];
  }
  /// The source's amplitude (SourceSpec::amplitude).
  double sourceAmplitude(std::size_t s) const { return source_amplitude_[s]; }

  /// Bytes of the shared tables (coefficients, materials); a solver adds its own fields.
  std::size_t sharedBytes() const;

 private:
  ModelSpec spec_;
  int nx_ = 0, ny_ = 0, traces_ = 1, iterations_ = 0;
  double dx_ = 0, dy_ = 0, dz_ = 0, dt_ = 0, time_window_s_ = 0;
  std::vector<GridMaterial> materials_;
  std::vector<std::uint32_t> id_ez_, id_hx_, id_hy_;
  std::vector<float> ez_ca_, ez_cb_, hx_da_, hx_db_, hy_da_, hy_db_;
  bool uniform_h_ = true;
  std::vector<PmlSlab> pml_;
  std::vector<GridPoint> src_base_, rx_base_;
  GridPoint src_step_, rx_step_;
  std::vector<std::vector<float>> source_signal_;
  std::vector<std::size_t> source_signal_index_;
  std::vector<double> source_amplitude_;

  friend class FdtdModelBuilder;
};

/// gprMax's round_value: nearest integer, exact halves rounded towards zero.
long roundHalfDown(double value);

}  // namespace gprmap::sim
