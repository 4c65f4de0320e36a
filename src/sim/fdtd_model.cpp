#include "gprmap/sim/fdtd_model.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "gprmap/core/error.h"
#include "gprmap/core/logging.h"
#include "gprmap/core/units.h"

namespace gprmap::sim {

long roundHalfDown(double value) {
  const double lower = std::floor(value);
  return static_cast<long>(value - lower > 0.5 ? lower + 1.0 : lower);
}

namespace {
constexpr std::uint32_t kFreeSpaceId = 1;
}  // namespace

/// Builds an FdtdModel step by step; keeps the intermediate cell arrays (solid, rigid flags).
class FdtdModelBuilder {
 public:
  FdtdModelBuilder(const ModelSpec& spec, int traces, const CellGrid* cells) : m_(), cells_(cells) {
    m_.spec_ = spec;
    m_.traces_ = traces;
  }

  FdtdModel build() {
    discretize();
    addMaterials();
    placeSourcesAndReceivers();
    if (cells_) {
      checkCells();
      buildPml();
      fillCellCoefficients();
      return std::move(m_);
    }
    rasterizeGeometry();
    buildPml();  // uses `solid_` before smoothing, as gprMax does
    smoothEdges();
    fillCoefficients();
    return std::move(m_);
  }

 private:
  [[noreturn]] void fail(int line, const std::string& why) const {
    if (line > 0) throw ConfigError(fmt::format("{}:{}: {}", m_.spec_.source_path, line, why));
    throw ConfigError(fmt::format("{}: {}", m_.spec_.source_path, why));
  }

  std::size_t cell(int i, int j) const { return static_cast<std::size_t>(i) * m_.ny_ + j; }
  std::size_t node(int i, int j) const { return static_cast<std::size_t>(i) * (m_.ny_ + 1) + j; }

  void discretize() {
    const ModelSpec& s = m_.spec_;
    if (m_.traces_ < 1) fail(0, fmt::format("number of traces must be >= 1, got {}", m_.traces_));
    m_.dx_ = s.spacing_m.x();
    m_.dy_ = s.spacing_m.y();
    m_.dz_ = s.spacing_m.z();
    const long nx = roundHalfDown(s.domain_m.x() / m_.dx_);
    const long ny = roundHalfDown(s.domain_m.y() / m_.dy_);
    const long nz = roundHalfDown(s.domain_m.z() / m_.dz_);
    if (nz != 1) {
      fail(0, fmt::format("the domain is {} cells thick in z; gprmap simulates 2D TMz models, "
                          "which are exactly one cell (dz) thick",
                          nz));
    }
    if (nx < 3 || ny < 3) fail(0, fmt::format("the domain of {} x {} cells is too small", nx, ny));
    if (static_cast<double>(nx) * static_cast<double>(ny) > 4e8) {
      fail(0, fmt::format("the domain of {} x {} cells is too large", nx, ny));
    }
    // The shared grids (36 bytes a cell), one solver's fields (12) and the builder's maps (9):
    // refused here rather than failing to allocate part way.
    const double need_bytes = 60.0 * static_cast<double>(nx) * static_cast<double>(ny);
    const double have_bytes = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
                              static_cast<double>(::sysconf(_SC_PAGE_SIZE));
    if (have_bytes > 0 && need_bytes > have_bytes) {
      fail(0, fmt::format("the domain of {} x {} cells needs about {:.1f} GiB, more than this "
                          "machine's {:.1f} GiB",
                          nx, ny, need_bytes / 1073741824.0, have_bytes / 1073741824.0));
    }
    m_.nx_ = static_cast<int>(nx);
    m_.ny_ = static_cast<int>(ny);
    m_.dt_ = 1.0 / (units::kSpeedOfLight_m_per_s *
                    std::sqrt(1.0 / (m_.dx_ * m_.dx_) + 1.0 / (m_.dy_ * m_.dy_)));
    constexpr double kMaxIterations = 1e7;  // 1e11 cell updates on a 100 x 100 grid: hours
    const double it = s.time_window_iterations ? static_cast<double>(*s.time_window_iterations)
                                               : std::ceil(*s.time_window_s / m_.dt_) + 1.0;
    if (!(it <= kMaxIterations)) {
      fail(0, fmt::format("a time window of {:.4g} iterations (dt {:.4g} ps) is too long; at most "
                          "{:.0f}",
                          it, m_.dt_ * 1e12, kMaxIterations));
    }
    m_.iterations_ = static_cast<int>(it);
    m_.time_window_s_ = s.time_window_iterations ? (m_.iterations_ - 1) * m_.dt_ : *s.time_window_s;
    for (int side = 0; side < 6; ++side) {
      if (side == 2 || side == 5) continue;  // z in 2D: no PML
      const int n = s.pml_cells[side];
      const int cells = (side % 3 == 0) ? m_.nx_ : m_.ny_;
      if (2 * n >= cells) {
        fail(0, fmt::format("PML of {} cells does not fit a domain of {} cells", n, cells));
      }
    }
  }

  void addMaterials() {
    const double inf = std::numeric_limits<double>::infinity();
    m_.materials_.push_back({"pec", 1.0, inf, 1.0, 0.0, true, false});
    m_.materials_.push_back({"free_space", 1.0, 0.0, 1.0, 0.0, false, false});
    for (const MaterialSpec& ms : m_.spec_.materials) {
      m_.materials_.push_back({ms.name, ms.eps_r, ms.sigma_S_per_m, ms.mu_r, ms.sigma_m_ohm_per_m,
                               std::isinf(ms.sigma_S_per_m), false});
    }
  }

  std::uint32_t materialId(const std::string& name) const {
    for (std::size_t i = 0; i < m_.materials_.size(); ++i) {
      if (m_.materials_[i].name == name) return static_cast<std::uint32_t>(i);
    }
    return kFreeSpaceId;  // unreachable: the parser checked every reference
  }

  GridPoint toNode(const Eigen::Vector3d& p) const {
    return {static_cast<int>(roundHalfDown(p.x() / m_.dx_)),
            static_cast<int>(roundHalfDown(p.y() / m_.dy_))};
  }

  void checkInside(GridPoint base, GridPoint step, const char* what, int line) const {
    for (int t : {0, m_.traces_ - 1}) {
      const int i = base.i + t * step.i;
      const int j = base.j + t * step.j;
      if (i < 0 || i > m_.nx_ || j < 0 || j > m_.ny_) {
        if (t == 0) {
          fail(line, fmt::format("{} at node ({}, {}) is outside the domain of {} x {} cells", what,
                                 i, j, m_.nx_, m_.ny_));
        }
        fail(line, fmt::format("{} is stepped out of the domain: trace {} would be at node "
                               "({}, {}), the domain has {} x {} cells",
                               what, t + 1, i, j, m_.nx_, m_.ny_));
      }
    }
    const auto& pml = m_.spec_.pml_cells;
    if (base.i < pml[0] || base.i > m_.nx_ - pml[3] || base.j < pml[1] ||
        base.j > m_.ny_ - pml[4]) {
      log::warn("{}:{}: {} lies inside the PML", m_.spec_.source_path, line, what);
    }
  }

  void placeSourcesAndReceivers() {
    const ModelSpec& s = m_.spec_;
    m_.src_step_ = toNode(s.src_steps_m);
    m_.rx_step_ = toNode(s.rx_steps_m);
    std::map<std::tuple<std::string, double, double>, std::size_t> signals;  // shared signals
    for (const SourceSpec& src : s.sources) {
      if ((src.position_m.array() < 0.0).any())
        fail(src.line, "source coordinates must not be negative");
      GridPoint n = toNode(src.position_m);
      checkInside(n, m_.src_step_, "source", src.line);
      m_.src_base_.push_back(n);
      const Waveform* w = nullptr;
      for (const Waveform& cand : s.waveforms) {
        if (cand.id == src.waveform_id) w = &cand;
      }
      const double stop = src.stop_s.value_or(m_.time_window_s_);
      if (m_.time_window_s_ <= src.start_s + w->onset_s()) {
        fail(src.line, fmt::format("time window of {:.4g} ns is too short: the source's pulse "
                                   "peaks at {:.4g} ns",
                                   m_.time_window_s_ * 1e9, (src.start_s + w->onset_s()) * 1e9));
      }
      m_.source_amplitude_.push_back(src.amplitude);
      const auto key = std::make_tuple(src.waveform_id, src.start_s, stop);
      if (auto it = signals.find(key); it != signals.end()) {
        m_.source_signal_index_.push_back(it->second);
        continue;
      }
      std::vector<float> signal(static_cast<std::size_t>(m_.iterations_), 0.0f);
      for (int n_it = 0; n_it < m_.iterations_; ++n_it) {
        const double t = n_it * m_.dt_;
        if (t >= src.start_s && t <= stop)
          signal[n_it] = static_cast<float>(w->value(t - src.start_s));
      }
      signals.emplace(key, m_.source_signal_.size());
      m_.source_signal_index_.push_back(m_.source_signal_.size());
      m_.source_signal_.push_back(std::move(signal));
    }
    for (const ReceiverSpec& rx : s.receivers) {
      if ((rx.position_m.array() < 0.0).any())
        fail(rx.line, "receiver coordinates must not be negative");
      GridPoint n = toNode(rx.position_m);
      checkInside(n, m_.rx_step_, "receiver", rx.line);
      m_.rx_base_.push_back(n);
    }
  }

  /// Cell range [first, last) along one axis for a geometry command; fails if out of the domain.
  std::pair<int, int> span(double a, double b, double d, int cells, int line, char axis) const {
    const long s = roundHalfDown(a / d);
    const long f = roundHalfDown(b / d);
    if (s < 0 || f > cells) {
      fail(line, fmt::format("object extends outside the domain in {} ({} to {} m)", axis, a, b));
    }
    return {static_cast<int>(s), static_cast<int>(f)};
  }

  void setCell(int i, int j, std::uint32_t id, bool rigid) {
    solid_[cell(i, j)] = id;
    rigid_[cell(i, j)] = rigid ? 1 : 0;
  }

  void rasterizeGeometry() {
    const int nx = m_.nx_, ny = m_.ny_;
    solid_.assign(static_cast<std::size_t>(nx) * ny, kFreeSpaceId);
    rigid_.assign(solid_.size(), 0);
    m_.id_ez_.assign(m_.fieldSize(), kFreeSpaceId);
    m_.id_hx_ = m_.id_ez_;
    m_.id_hy_ = m_.id_ez_;
    for (const GeometrySpec& g : m_.spec_.geometry) {
      const std::uint32_t id = materialId(g.material);
      const bool smooth = g.averaging && !m_.materials_[id].pec;
      if (g.kind == GeometrySpec::Kind::kBox) {
        auto [xs, xf] = span(g.p1_m.x(), g.p2_m.x(), m_.dx_, nx, g.line, 'x');
        auto [ys, yf] = span(g.p1_m.y(), g.p2_m.y(), m_.dy_, ny, g.line, 'y');
        auto [zs, zf] = span(g.p1_m.z(), g.p2_m.z(), m_.dz_, 1, g.line, 'z');
        if (zs > 0 || zf < 1) continue;  // does not cover the 2D slice
        for (int i = xs; i < xf; ++i)
          for (int j = ys; j < yf; ++j) setCell(i, j, id, !smooth);
        for (int i = xs; i <= xf; ++i)
          for (int j = ys; j <= yf; ++j) m_.id_ez_[node(i, j)] = id;
        for (int i = xs; i <= xf; ++i)
          for (int j = ys; j < yf; ++j) m_.id_hx_[node(i, j)] = id;
        for (int i = xs; i < xf; ++i)
          for (int j = ys; j <= yf; ++j) m_.id_hy_[node(i, j)] = id;
      } else {
        rasterizeCylinder(g, id, smooth);
      }
    }
  }

  void rasterizeCylinder(const GeometrySpec& g, std::uint32_t id, bool smooth) {
    const int nx = m_.nx_, ny = m_.ny_;
    const double x1 = roundHalfDown(g.p1_m.x() / m_.dx_) * m_.dx_;
    const double y1 = roundHalfDown(g.p1_m.y() / m_.dy_) * m_.dy_;
    const double x2 = roundHalfDown(g.p2_m.x() / m_.dx_) * m_.dx_;
    const double y2 = roundHalfDown(g.p2_m.y() / m_.dy_) * m_.dy_;
    if (x1 != x2 || y1 != y2) {
      fail(g.line,
           "#cylinder: in a 2D model the axis must be along z (both face centres at the "
           "same x and y)");
    }
    auto [zs, zf] = span(std::min(g.p1_m.z(), g.p2_m.z()), std::max(g.p1_m.z(), g.p2_m.z()), m_.dz_,
                         1, g.line, 'z');
    if (zs > 0 || zf < 1) return;
    const double r = g.radius_m;
    const int xs = std::max(0, static_cast<int>(roundHalfDown((x1 - r) / m_.dx_)) - 1);
    const int xf = std::min(nx, static_cast<int>(roundHalfDown((x1 + r) / m_.dx_)) + 1);
    const int ys = std::max(0, static_cast<int>(roundHalfDown((y1 - r) / m_.dy_)) - 1);
    const int yf = std::min(ny, static_cast<int>(roundHalfDown((y1 + r) / m_.dy_)) + 1);
    // gprMax evaluates this test with float32 arguments; do the same so boundary cells agree.
    const float fdx = static_cast<float>(m_.dx_), fdy = static_cast<float>(m_.dy_);
    const float fx1 = static_cast<float>(x1), fy1 = static_cast<float>(y1);
    const double fr = static_cast<float>(r);
    for (int i = xs; i < xf; ++i) {
      for (int j = ys; j < yf; ++j) {
        const double px = static_cast<double>(static_cast<float>(i) * fdx) + 0.5 * fdx - fx1;
        const double py = static_cast<double>(static_cast<float>(j) * fdy) + 0.5 * fdy - fy1;
        if (std::sqrt(px * px + py * py) > fr) continue;
        setCell(i, j, id, !smooth);
        for (int a = 0; a <= 1; ++a)
          for (int b = 0; b <= 1; ++b) m_.id_ez_[node(i + a, j + b)] = id;
        m_.id_hx_[node(i, j)] = m_.id_hx_[node(i + 1, j)] = id;
        m_.id_hy_[node(i, j)] = m_.id_hy_[node(i, j + 1)] = id;
      }
    }
  }

  std::uint32_t averaged(std::vector<std::uint32_t> ids) {
    std::sort(ids.begin(), ids.end());
    auto it = averages_.find(ids);
    if (it != averages_.end()) return it->second;
    GridMaterial a;
    a.averaged = true;
    a.eps_r = a.sigma_S_per_m = a.mu_r = a.sigma_m_ohm_per_m = 0.0;
    for (std::uint32_t id : ids) {
      const GridMaterial& src = m_.materials_[id];
      a.name += (a.name.empty() ? "" : "+") + src.name;
      a.eps_r += src.eps_r / ids.size();
      a.sigma_S_per_m += src.sigma_S_per_m / ids.size();
      a.mu_r += src.mu_r / ids.size();
      a.sigma_m_ohm_per_m += src.sigma_m_ohm_per_m / ids.size();
    }
    const auto id = static_cast<std::uint32_t>(m_.materials_.size());
    m_.materials_.push_back(a);
    averages_.emplace(ids, id);
    return id;
  }

  std::uint32_t uniformOrAverage(std::vector<std::uint32_t> ids) {
    if (std::all_of(ids.begin(), ids.end(), [&](std::uint32_t v) { return v == ids[0]; })) {
      return ids[0];
    }
    return averaged(std::move(ids));
  }

  void smoothEdges() {
    const int nx = m_.nx_, ny = m_.ny_;
    for (int i = 1; i < nx; ++i) {
      for (int j = 1; j < ny; ++j) {
        if (rigid_[cell(i, j)] || rigid_[cell(i - 1, j)] || rigid_[cell(i - 1, j - 1)] ||
            rigid_[cell(i, j - 1)]) {
          continue;
        }
        m_.id_ez_[node(i, j)] =
            uniformOrAverage({solid_[cell(i, j)], solid_[cell(i - 1, j)],
                              solid_[cell(i - 1, j - 1)], solid_[cell(i, j - 1)]});
      }
    }
    for (int i = 1; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        if (rigid_[cell(i, j)] || rigid_[cell(i - 1, j)]) continue;
        m_.id_hx_[node(i, j)] = uniformOrAverage({solid_[cell(i, j)], solid_[cell(i - 1, j)]});
      }
    }
    for (int i = 0; i < nx; ++i) {
      for (int j = 1; j < ny; ++j) {
        if (rigid_[cell(i, j)] || rigid_[cell(i, j - 1)]) continue;
        m_.id_hy_[node(i, j)] = uniformOrAverage({solid_[cell(i, j)], solid_[cell(i, j - 1)]});
      }
    }
  }

  void buildPml() {
    const auto& cells = m_.spec_.pml_cells;
    const int nx = m_.nx_, ny = m_.ny_;
    // gprMax builds x0, y0, xmax, ymax in this order and computes sigma_max once, for the first
    // slab, from the mean material of that slab's first cell column/row.
    struct SideInfo {
      PmlSlab::Side side;
      int thickness;
    };
    const SideInfo sides[] = {{PmlSlab::Side::kX0, cells[0]},
                              {PmlSlab::Side::kY0, cells[1]},
                              {PmlSlab::Side::kXMax, cells[3]},
                              {PmlSlab::Side::kYMax, cells[4]}};
    double sigma_max = -1.0;
    constexpr int kOrder = 4;
    for (const SideInfo& s : sides) {
      if (s.thickness == 0) continue;
      const int n = s.thickness;
      PmlSlab slab;
      slab.side = s.side;
      slab.thickness = n;
      const bool is_x = slab.isX();
      if (sigma_max < 0.0) {
        double er = 0.0, mr = 0.0;
        const int count = is_x ? ny : nx;
        const int fixed = (s.side == PmlSlab::Side::kXMax)   ? nx - n
                          : (s.side == PmlSlab::Side::kYMax) ? ny - n
                                                             : 0;
        for (int k = 0; k < count; ++k) {
          const std::size_t c = is_x ? cell(fixed, k) : cell(k, fixed);
          if (cells_) {
            er += cells_->pec[c] ? 1.0 : cells_->eps_r[c];
            mr += 1.0;
          } else {
            const GridMaterial& mat = m_.materials_[solid_[c]];
            er += mat.eps_r;
            mr += mat.mu_r;
          }
        }
        er /= count;
        mr /= count;
        const double d = is_x ? m_.dx_ : m_.dy_;
        sigma_max = 0.8 * (kOrder + 1) / (units::kZ0_ohm * d * std::sqrt(er * mr));
      }
      const int cells_along = is_x ? nx : ny;
      const bool minus = s.side == PmlSlab::Side::kX0 || s.side == PmlSlab::Side::kY0;
      // Profile index p counts from the inner face (0) outwards; E at depth p, H at p + 0.5.
      if (minus) {
        slab.e_first = 1;  // nodes n - p for p = n-1..0 ... node n has p = 0
        slab.e_last = n;
        slab.h_first = 0;  // faces n-1-p
        slab.h_last = n - 1;
      } else {
        slab.e_first = cells_along - n;  // nodes xs + p
        slab.e_last = cells_along - 1;
        slab.h_first = cells_along - n;
        slab.h_last = cells_along - 1;
      }
      auto fill = [&](int first, int last, bool electric, std::vector<float>& ra1,
                      std::vector<float>& rb, std::vector<float>& re, std::vector<float>& rf) {
        for (int idx = first; idx <= last; ++idx) {
          int p;
          if (minus) {
            p = electric ? n - idx : n - 1 - idx;
          } else {
            p = idx - (cells_along - n);
          }
          const double depth = electric ? p : p + 0.5;
          const double sigma = sigma_max * std::pow(depth / n, kOrder);
          const double kappa = 1.0, alpha = 0.0;
          const double e0 = units::kEps0_F_per_m, dt = m_.dt_;
          const double tmp = 2.0 * e0 * kappa + dt * (alpha * kappa + sigma);
          ra1.push_back(static_cast<float>((2.0 * e0 + dt * alpha) / tmp) - 1.0f);
          rb.push_back(static_cast<float>(2.0 * e0 * kappa / tmp));
          re.push_back(static_cast<float>((2.0 * e0 * kappa - dt * (alpha * kappa + sigma)) / tmp));
          rf.push_back(static_cast<float>(2.0 * sigma * dt / (kappa * tmp)));
        }
      };
      fill(slab.e_first, slab.e_last, true, slab.e_ra1, slab.e_rb, slab.e_re, slab.e_rf);
      fill(slab.h_first, slab.h_last, false, slab.h_ra1, slab.h_rb, slab.h_re, slab.h_rf);
      m_.pml_.push_back(std::move(slab));
    }
  }

  /// gprMax's electric update coefficients CA = EB / EA and 1 / EA (0 and 0 for PEC).
  std::pair<float, float> electricCoefficients(double eps_r, double sigma, bool pec) const {
    if (pec) return {0.0f, 0.0f};
    const double e0 = units::kEps0_F_per_m, dt = m_.dt_;
    const double ea = e0 * eps_r / dt + 0.5 * sigma;
    const double eb = e0 * eps_r / dt - 0.5 * sigma;
    return {static_cast<float>(eb / ea), static_cast<float>(1.0 / ea)};
  }

  void checkCells() const {
    const CellGrid& c = *cells_;
    const auto n = static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny);
    if (c.nx != m_.nx_ || c.ny != m_.ny_ || c.eps_r.size() != n || c.sigma_S_per_m.size() != n ||
        c.pec.size() != n) {
      fail(0, fmt::format("cell grid of {} x {} cells does not match the domain of {} x {} cells",
                          c.nx, c.ny, m_.nx_, m_.ny_));
    }
  }

  void fillCellCoefficients() {
    const CellGrid& c = *cells_;
    const int nx = m_.nx_, ny = m_.ny_;
    const std::size_t n = m_.fieldSize();
    m_.id_ez_.assign(n, kFreeSpaceId);
    m_.id_hx_ = m_.id_ez_;
    m_.id_hy_ = m_.id_ez_;
    m_.ez_ca_.assign(n, 0.0f);
    m_.ez_cb_.assign(n, 0.0f);
    for (int i = 1; i < nx; ++i) {
      for (int j = 1; j < ny; ++j) {
        const std::size_t around[4] = {cell(i, j), cell(i - 1, j), cell(i - 1, j - 1),
                                       cell(i, j - 1)};
        bool pec = false;
        double eps = 0.0, sigma = 0.0;
        for (std::size_t k : around) {
          pec = pec || c.pec[k];
          eps += 0.25 * c.eps_r[k];
          sigma += 0.25 * c.sigma_S_per_m[k];
        }
        std::tie(m_.ez_ca_[node(i, j)], m_.ez_cb_[node(i, j)]) =
            electricCoefficients(eps, sigma, pec);
      }
    }
    const double mu0 = units::kMu0_H_per_m, dt = m_.dt_;
    m_.hx_da_.assign(n, 1.0f);
    m_.hx_db_.assign(n, static_cast<float>(dt / mu0));
    m_.hy_da_ = m_.hx_da_;
    m_.hy_db_ = m_.hx_db_;
    m_.uniform_h_ = true;
  }

  void fillCoefficients() {
    const double mu0 = units::kMu0_H_per_m, dt = m_.dt_;
    std::vector<float> ca, cb, da, db;
    for (const GridMaterial& mat : m_.materials_) {
      const auto [a, b] = electricCoefficients(mat.eps_r, mat.sigma_S_per_m, mat.pec);
      ca.push_back(a);
      cb.push_back(b);
      const double ha = mu0 * mat.mu_r / dt + 0.5 * mat.sigma_m_ohm_per_m;
      const double hb = mu0 * mat.mu_r / dt - 0.5 * mat.sigma_m_ohm_per_m;
      da.push_back(static_cast<float>(hb / ha));
      db.push_back(static_cast<float>(1.0 / ha));
    }
    const std::size_t n = m_.fieldSize();
    m_.ez_ca_.resize(n);
    m_.ez_cb_.resize(n);
    m_.hx_da_.resize(n);
    m_.hx_db_.resize(n);
    m_.hy_da_.resize(n);
    m_.hy_db_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      m_.ez_ca_[k] = ca[m_.id_ez_[k]];
      m_.ez_cb_[k] = cb[m_.id_ez_[k]];
      m_.hx_da_[k] = da[m_.id_hx_[k]];
      m_.hx_db_[k] = db[m_.id_hx_[k]];
      m_.hy_da_[k] = da[m_.id_hy_[k]];
      m_.hy_db_[k] = db[m_.id_hy_[k]];
    }
    m_.uniform_h_ = true;
    for (std::size_t k = 1; k < n && m_.uniform_h_; ++k) {
      m_.uniform_h_ = m_.hx_da_[k] == m_.hx_da_[0] && m_.hx_db_[k] == m_.hx_db_[0] &&
                      m_.hy_da_[k] == m_.hx_da_[0] && m_.hy_db_[k] == m_.hx_db_[0];
    }
  }

  FdtdModel m_;
  const CellGrid* cells_;
  std::vector<std::uint32_t> solid_;
  std::vector<std::uint8_t> rigid_;
  std::map<std::vector<std::uint32_t>, std::uint32_t> averages_;
};

FdtdModel FdtdModel::build(const ModelSpec& spec, int traces) {
  return FdtdModelBuilder(spec, traces, nullptr).build();
}

FdtdModel FdtdModel::build(const ModelSpec& spec, int traces, const CellGrid& cells) {
  if (!spec.geometry.empty()) {
    throw ConfigError(
        fmt::format("{}: a model given cell by cell has no geometry commands", spec.source_path));
  }
  return FdtdModelBuilder(spec, traces, &cells).build();
}

GridPoint FdtdModel::sourceNode(std::size_t s, int trace) const {
  return {src_base_[s].i + trace * src_step_.i, src_base_[s].j + trace * src_step_.j};
}

GridPoint FdtdModel::receiverNode(std::size_t r, int trace) const {
  return {rx_base_[r].i + trace * rx_step_.i, rx_base_[r].j + trace * rx_step_.j};
}

std::size_t FdtdModel::sharedBytes() const {
  std::size_t b = 6 * fieldSize() * sizeof(float) + 3 * fieldSize() * sizeof(std::uint32_t);
  for (const auto& s : source_signal_) b += s.size() * sizeof(float);
  return b;
}

}  // namespace gprmap::sim
