#include "gprmap/sim/fdtd_solver.h"

#include <algorithm>

#include "gprmap/core/error.h"

namespace gprmap::sim {
namespace {
constexpr int kCancelCheckEvery = 256;
}

FdtdSolver::FdtdSolver(const FdtdModel& model) : model_(model) {
  const std::size_t n = model.fieldSize();
  ez_.assign(n, 0.0f);
  hx_.assign(n, 0.0f);
  hy_.assign(n, 0.0f);
  for (const PmlSlab& s : model.pmlSlabs()) {
    const std::size_t tangential = static_cast<std::size_t>(s.isX() ? model.ny() + 1 : model.nx() + 1);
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

// Hx(i, j+1/2) for i in [1, nx), j in [0, ny);  Hy(i+1/2, j) for i in [0, nx), j in [1, ny).
void FdtdSolver::updateMagnetic() {
  const int nx = model_.nx(), ny = model_.ny(), s = model_.stride();
  const float rdx = static_cast<float>(1.0 / model_.dx());
  const float rdy = static_cast<float>(1.0 / model_.dy());
  float* __restrict hx = hx_.data();
  float* __restrict hy = hy_.data();
  const float* __restrict ez = ez_.data();
  if (model_.uniformH()) {
    const float da = model_.hxDa()[0];
    const float dbx = model_.hxDb()[0] * rdx;
    const float dby = model_.hxDb()[0] * rdy;
    for (int i = 0; i < nx; ++i) {
      const float* __restrict ez0 = ez + static_cast<std::ptrdiff_t>(i) * s;
      const float* __restrict ez1 = ez0 + s;
      float* __restrict hxr = hx + static_cast<std::ptrdiff_t>(i) * s;
      float* __restrict hyr = hy + static_cast<std::ptrdiff_t>(i) * s;
      if (i > 0) {
        for (int j = 0; j < ny; ++j) hxr[j] = da * hxr[j] - dby * (ez0[j + 1] - ez0[j]);
      }
      for (int j = 1; j < ny; ++j) hyr[j] = da * hyr[j] + dbx * (ez1[j] - ez0[j]);
    }
    return;
  }
  const float* __restrict xda = model_.hxDa().data();
  const float* __restrict xdb = model_.hxDb().data();
  const float* __restrict yda = model_.hyDa().data();
  const float* __restrict ydb = model_.hyDb().data();
  for (int i = 0; i < nx; ++i) {
    const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(i) * s;
    if (i > 0) {
      for (int j = 0; j < ny; ++j) {
        hx[r + j] = xda[r + j] * hx[r + j] - xdb[r + j] * rdy * (ez[r + j + 1] - ez[r + j]);
      }
    }
    for (int j = 1; j < ny; ++j) {
      hy[r + j] = yda[r + j] * hy[r + j] + ydb[r + j] * rdx * (ez[r + s + j] - ez[r + j]);
    }
  }
}

// Ez(i, j) for i in [1, nx), j in [1, ny); the outer boundary stays 0 (PEC).
void FdtdSolver::updateElectric() {
  const int nx = model_.nx(), ny = model_.ny(), s = model_.stride();
  const float rdx = static_cast<float>(1.0 / model_.dx());
  const float rdy = static_cast<float>(1.0 / model_.dy());
  float* __restrict ez = ez_.data();
  const float* __restrict hx = hx_.data();
  const float* __restrict hy = hy_.data();
  const float* __restrict ca = model_.ezCa().data();
  const float* __restrict cb = model_.ezCb().data();
  for (int i = 1; i < nx; ++i) {
    const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(i) * s;
    for (int j = 1; j < ny; ++j) {
      ez[r + j] = ca[r + j] * ez[r + j] +
                  cb[r + j] * (rdx * (hy[r + j] - hy[r - s + j]) - rdy * (hx[r + j] - hx[r + j - 1]));
    }
  }
}

// gprMax's HORIPML (order 1) corrections: field += coeff * ((RA - 1) dF + RB Phi),
// Phi = RE Phi - RF dF, with dF the spatial derivative across the slab's normal.
void FdtdSolver::updateMagneticPml() {
  const int nx = model_.nx(), ny = model_.ny(), s = model_.stride();
  const float rdx = static_cast<float>(1.0 / model_.dx());
  const float rdy = static_cast<float>(1.0 / model_.dy());
  const float* __restrict ez = ez_.data();
  for (std::size_t k = 0; k < model_.pmlSlabs().size(); ++k) {
    const PmlSlab& slab = model_.pmlSlabs()[k];
    float* __restrict phi = phi_h_[k].data();
    if (slab.isX()) {  // Hy(ii + 1/2, j) += db (RA-1) dEz/dx ...
      float* __restrict hy = hy_.data();
      const float* __restrict db = model_.hyDb().data();
      for (int ii = slab.h_first; ii <= slab.h_last; ++ii) {
        const int p = ii - slab.h_first;
        const float ra1 = slab.h_ra1[p], rb = slab.h_rb[p], re = slab.h_re[p], rf = slab.h_rf[p];
        const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(ii) * s;
        float* __restrict ph = phi + static_cast<std::ptrdiff_t>(p) * s;
        for (int j = 1; j < ny; ++j) {
          const float d = (ez[r + s + j] - ez[r + j]) * rdx;
          hy[r + j] += db[r + j] * (ra1 * d + rb * ph[j]);
          ph[j] = re * ph[j] - rf * d;
        }
      }
    } else {  // Hx(i, jj + 1/2) -= db ((RA-1) dEz/dy + RB Phi)
      float* __restrict hx = hx_.data();
      const float* __restrict db = model_.hxDb().data();
      const int n = slab.h_last - slab.h_first + 1;
      for (int i = 1; i < nx; ++i) {
        const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(i) * s + slab.h_first;
        float* __restrict ph = phi + static_cast<std::ptrdiff_t>(i) * n;
        for (int p = 0; p < n; ++p) {
          const float d = (ez[r + p + 1] - ez[r + p]) * rdy;
          hx[r + p] -= db[r + p] * (slab.h_ra1[p] * d + slab.h_rb[p] * ph[p]);
          ph[p] = slab.h_re[p] * ph[p] - slab.h_rf[p] * d;
        }
      }
    }
  }
}

void FdtdSolver::updateElectricPml() {
  const int nx = model_.nx(), ny = model_.ny(), s = model_.stride();
  const float rdx = static_cast<float>(1.0 / model_.dx());
  const float rdy = static_cast<float>(1.0 / model_.dy());
  float* __restrict ez = ez_.data();
  const float* __restrict cb = model_.ezCb().data();
  for (std::size_t k = 0; k < model_.pmlSlabs().size(); ++k) {
    const PmlSlab& slab = model_.pmlSlabs()[k];
    float* __restrict phi = phi_e_[k].data();
    if (slab.isX()) {  // Ez += cb ((RA-1) dHy/dx + RB Phi)
      const float* __restrict hy = hy_.data();
      for (int ii = slab.e_first; ii <= slab.e_last; ++ii) {
        const int p = ii - slab.e_first;
        const float ra1 = slab.e_ra1[p], rb = slab.e_rb[p], re = slab.e_re[p], rf = slab.e_rf[p];
        const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(ii) * s;
        float* __restrict ph = phi + static_cast<std::ptrdiff_t>(p) * s;
        for (int j = 1; j < ny; ++j) {
          const float d = (hy[r + j] - hy[r - s + j]) * rdx;
          ez[r + j] += cb[r + j] * (ra1 * d + rb * ph[j]);
          ph[j] = re * ph[j] - rf * d;
        }
      }
    } else {  // Ez -= cb ((RA-1) dHx/dy + RB Phi)
      const float* __restrict hx = hx_.data();
      const int n = slab.e_last - slab.e_first + 1;
      for (int i = 1; i < nx; ++i) {
        const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(i) * s + slab.e_first;
        float* __restrict ph = phi + static_cast<std::ptrdiff_t>(i) * n;
        for (int p = 0; p < n; ++p) {
          const float d = (hx[r + p] - hx[r + p - 1]) * rdy;
          ez[r + p] -= cb[r + p] * (slab.e_ra1[p] * d + slab.e_rb[p] * ph[p]);
          ph[p] = slab.e_re[p] * ph[p] - slab.e_rf[p] * d;
        }
      }
    }
  }
}

std::vector<ReceiverRecord> FdtdSolver::run(int trace, const CancellationToken* cancel) {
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
    src_scale[k] = static_cast<float>(model_.ezCb()[src_index[k]] / cell_area);
  }
  for (int n = 0; n < iterations; ++n) {
    for (std::size_t r = 0; r < nrx; ++r) {
      records[r].ez[n] = ez_[rx_index[r]];
      records[r].hx[n] = hx_[rx_index[r]];
      records[r].hy[n] = hy_[rx_index[r]];
    }
    updateMagnetic();
    updateMagneticPml();
    updateElectric();
    updateElectricPml();
    for (std::size_t k = 0; k < nsrc; ++k) {
      ez_[src_index[k]] -= src_scale[k] * model_.sourceSignal(k)[n];
    }
    if (cancel && n % kCancelCheckEvery == 0 && cancel->cancelled()) {
      throw CancelledError("simulation cancelled");
    }
  }
  return records;
}

}  // namespace gprmap::sim
