#include "gprmap/sim/fdtd_solver.h"

#include <algorithm>

#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"

namespace gprmap::sim {
namespace {

// gprMax's HORIPML (order 1) correction of n field values inside a PML slab:
//   dF = (hi - lo) / d;  field += sign * coeff * ((RA - 1) dF + RB Phi);  Phi = RE Phi - RF dF.
// Kept out of line with restrict-qualified arguments so that GCC vectorizes it; the "graded" form
// takes per-element profile coefficients (slabs normal to the row), the "flat" form one set for
// the whole row (slabs across rows).
__attribute__((noinline)) void pmlGraded(float* __restrict field, const float* __restrict hi,
                                         const float* __restrict lo, const float* __restrict coeff,
                                         float* __restrict phi, const float* __restrict ra1,
                                         const float* __restrict rb, const float* __restrict re,
                                         const float* __restrict rf, int n, float inv_d,
                                         float sign) {
  for (int p = 0; p < n; ++p) {
    const float d = (hi[p] - lo[p]) * inv_d;
    field[p] += sign * coeff[p] * (ra1[p] * d + rb[p] * phi[p]);
    phi[p] = re[p] * phi[p] - rf[p] * d;
  }
}

__attribute__((noinline)) void pmlFlat(float* __restrict field, const float* __restrict hi,
                                       const float* __restrict lo, const float* __restrict coeff,
                                       float* __restrict phi, float ra1, float rb, float re,
                                       float rf, int n, float inv_d, float sign) {
  for (int p = 0; p < n; ++p) {
    const float d = (hi[p] - lo[p]) * inv_d;
    field[p] += sign * coeff[p] * (ra1 * d + rb * phi[p]);
    phi[p] = re * phi[p] - rf * d;
  }
}

}  // namespace

FdtdSolver::FdtdSolver(const FdtdModel& model)
    : model_(model),
      rdx_(static_cast<float>(1.0 / model.dx())),
      rdy_(static_cast<float>(1.0 / model.dy())) {
  const std::size_t n = model.fieldSize();
  ez_.assign(n, 0.0f);
  hx_.assign(n, 0.0f);
  hy_.assign(n, 0.0f);
  for (const PmlSlab& s : model.pmlSlabs()) {
    const std::size_t tangential =
        static_cast<std::size_t>(s.isX() ? model.ny() + 1 : model.nx() + 1);
    phi_e_.emplace_back(static_cast<std::size_t>(s.e_last - s.e_first + 1) * tangential, 0.0f);
    phi_h_.emplace_back(static_cast<std::size_t>(s.h_last - s.h_first + 1) * tangential, 0.0f);
  }
}

std::size_t FdtdSolver::bytes() const {
  std::size_t b = (ez_.size() + hx_.size() + hy_.size()) * sizeof(float);
  for (const auto& p : phi_e_) b += p.size() * sizeof(float);
  for (const auto& p : phi_h_) b += p.size() * sizeof(float);
  return b;
}

void FdtdSolver::reset() {
  std::fill(ez_.begin(), ez_.end(), 0.0f);
  std::fill(hx_.begin(), hx_.end(), 0.0f);
  std::fill(hy_.begin(), hy_.end(), 0.0f);
  for (auto& p : phi_e_) std::fill(p.begin(), p.end(), 0.0f);
  for (auto& p : phi_h_) std::fill(p.begin(), p.end(), 0.0f);
}

// One time step is a single sweep over the rows i = 0 .. nx-1: row i of Hx and Hy (which read Ez
// rows i and i+1, still at the old time), its PML corrections, then row i of Ez (which reads the
// new H rows i and i-1) and its PML corrections. This is the same arithmetic as separate H and E
// passes, but every row is reused from L1 cache instead of streaming the grid twice per step.
void FdtdSolver::step() {
  const int nx = model_.nx();
  for (int i = 0; i < nx; ++i) {
    updateMagneticRow(i);
    if (i > 0) updateElectricRow(i);
  }
}

// Hx(i, j+1/2) for i in [1, nx), j in [0, ny);  Hy(i+1/2, j) for i in [0, nx), j in [1, ny).
void FdtdSolver::updateMagneticRow(int i) {
  // Locals, not members: stores through the field pointers could otherwise alias them.
  const float rdx = rdx_, rdy = rdy_;
  const int ny = model_.ny(), s = model_.stride();
  const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(i) * s;
  float* __restrict hx = hx_.data() + r;
  float* __restrict hy = hy_.data() + r;
  const float* __restrict ez0 = ez_.data() + r;
  const float* __restrict ez1 = ez0 + s;
  if (model_.uniformH()) {
    const float da = model_.hxDa()[0];
    const float dbx = model_.hxDb()[0] * rdx;
    const float dby = model_.hxDb()[0] * rdy;
    if (i > 0) {
      for (int j = 0; j < ny; ++j) hx[j] = da * hx[j] - dby * (ez0[j + 1] - ez0[j]);
    }
    for (int j = 1; j < ny; ++j) hy[j] = da * hy[j] + dbx * (ez1[j] - ez0[j]);
  } else {
    const float* __restrict xda = model_.hxDa().data() + r;
    const float* __restrict xdb = model_.hxDb().data() + r;
    const float* __restrict yda = model_.hyDa().data() + r;
    const float* __restrict ydb = model_.hyDb().data() + r;
    if (i > 0) {
      for (int j = 0; j < ny; ++j) hx[j] = xda[j] * hx[j] - xdb[j] * rdy * (ez0[j + 1] - ez0[j]);
    }
    for (int j = 1; j < ny; ++j) hy[j] = yda[j] * hy[j] + ydb[j] * rdx * (ez1[j] - ez0[j]);
  }

  for (std::size_t k = 0; k < model_.pmlSlabs().size(); ++k) {
    const PmlSlab& slab = model_.pmlSlabs()[k];
    if (slab.isX()) {  // Hy(i + 1/2, j), j in [1, ny), corrected with dEz/dx
      if (i < slab.h_first || i > slab.h_last) continue;
      const int p = i - slab.h_first;
      pmlFlat(hy + 1, ez1 + 1, ez0 + 1, model_.hyDb().data() + r + 1,
              phi_h_[k].data() + static_cast<std::ptrdiff_t>(p) * s + 1, slab.h_ra1[p],
              slab.h_rb[p], slab.h_re[p], slab.h_rf[p], ny - 1, rdx, 1.0f);
    } else if (i > 0) {  // Hx(i, j + 1/2) for j in the slab, corrected with dEz/dy
      const int n = slab.h_last - slab.h_first + 1;
      const int f = slab.h_first;
      pmlGraded(hx + f, ez0 + f + 1, ez0 + f, model_.hxDb().data() + r + f,
                phi_h_[k].data() + static_cast<std::ptrdiff_t>(i) * n, slab.h_ra1.data(),
                slab.h_rb.data(), slab.h_re.data(), slab.h_rf.data(), n, rdy, -1.0f);
    }
  }
}

// Ez(i, j) for i in [1, nx), j in [1, ny); the outer boundary stays 0 (PEC).
void FdtdSolver::updateElectricRow(int i) {
  // Locals, not members: stores through the field pointers could otherwise alias them.
  const float rdx = rdx_, rdy = rdy_;
  const int ny = model_.ny(), s = model_.stride();
  const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(i) * s;
  float* __restrict ez = ez_.data() + r;
  const float* __restrict hx = hx_.data() + r;
  const float* __restrict hy = hy_.data() + r;
  const float* __restrict hy_prev = hy - s;
  const float* __restrict ca = model_.ezCa().data() + r;
  const float* __restrict cb = model_.ezCb().data() + r;
  for (int j = 1; j < ny; ++j) {
    ez[j] = ca[j] * ez[j] + cb[j] * (rdx * (hy[j] - hy_prev[j]) - rdy * (hx[j] - hx[j - 1]));
  }
  for (std::size_t k = 0; k < model_.pmlSlabs().size(); ++k) {
    const PmlSlab& slab = model_.pmlSlabs()[k];
    if (slab.isX()) {  // Ez(i, j), j in [1, ny), corrected with dHy/dx
      if (i < slab.e_first || i > slab.e_last) continue;
      const int p = i - slab.e_first;
      pmlFlat(ez + 1, hy + 1, hy_prev + 1, cb + 1,
              phi_e_[k].data() + static_cast<std::ptrdiff_t>(p) * s + 1, slab.e_ra1[p],
              slab.e_rb[p], slab.e_re[p], slab.e_rf[p], ny - 1, rdx, 1.0f);
    } else {  // Ez(i, j) for j in the slab, corrected with dHx/dy
      const int n = slab.e_last - slab.e_first + 1;
      const int f = slab.e_first;
      pmlGraded(ez + f, hx + f, hx + f - 1, cb + f,
                phi_e_[k].data() + static_cast<std::ptrdiff_t>(i) * n, slab.e_ra1.data(),
                slab.e_rb.data(), slab.e_re.data(), slab.e_rf.data(), n, rdy, -1.0f);
    }
  }
}

std::vector<ReceiverRecord> FdtdSolver::run(int trace, const CancellationToken* cancel,
                                            Progress* progress) {
  reset();
  const int iterations = model_.iterations();
  const std::size_t nrx = model_.spec().receivers.size();
  const std::size_t nsrc = model_.spec().sources.size();
  std::vector<ReceiverRecord> records(nrx);
  std::vector<std::size_t> rx_index(nrx);
  for (std::size_t r = 0; r < nrx; ++r) {
    const GridPoint p = model_.receiverNode(r, trace);
    rx_index[r] = static_cast<std::size_t>(p.i) * model_.stride() + p.j;
    records[r].ez.resize(iterations);
    records[r].hx.resize(iterations);
    records[r].hy.resize(iterations);
  }
  std::vector<std::size_t> src_index(nsrc);
  std::vector<float> src_scale(nsrc);
  // Hertzian dipole: Ez -= (1/EA) * J(t) * dl / (dx dy dz), dl = dz for z polarisation.
  const double cell_area = model_.dx() * model_.dy();
  for (std::size_t k = 0; k < nsrc; ++k) {
    const GridPoint p = model_.sourceNode(k, trace);
    src_index[k] = static_cast<std::size_t>(p.i) * model_.stride() + p.j;
    src_scale[k] =
        static_cast<float>(model_.ezCb()[src_index[k]] / cell_area * model_.sourceAmplitude(k));
  }
  int reported = 0;  // iterations already reported to `progress`
  for (int n = 0; n < iterations; ++n) {
    for (std::size_t r = 0; r < nrx; ++r) {
      records[r].ez[n] = ez_[rx_index[r]];
      records[r].hx[n] = hx_[rx_index[r]];
      records[r].hy[n] = hy_[rx_index[r]];
    }
    step();
    for (std::size_t k = 0; k < nsrc; ++k) {
      ez_[src_index[k]] -= src_scale[k] * model_.sourceSignal(k)[n];
    }
    if ((n + 1) % kProgressChunk == 0 || n + 1 == iterations) {
      if (cancel && cancel->cancelled()) {
        throwIfInterrupted("simulate");
        throw CancelledError("simulation cancelled");
      }
      if (progress) progress->advance(static_cast<std::size_t>(n + 1 - reported));
      reported = n + 1;
    }
  }
  return records;
}

}  // namespace gprmap::sim
