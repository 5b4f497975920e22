#include "seqsim/descriptors/azimuth_rotation_search.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <complex>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

enum class PlanKind { RealToComplex, ComplexToReal };

/// 1-D FFTW plans by kind and size, made once per process and never destroyed. FFTW's planner is
/// not thread-safe, so planning is serialised here; executing a plan on new arrays
/// (fftw_execute_dft_*) is, and FFTW_UNALIGNED allows any array.
fftw_plan plan(PlanKind kind, int n) {
  static std::mutex mutex;
  static std::map<std::pair<PlanKind, int>, fftw_plan> plans;
  std::lock_guard<std::mutex> lock(mutex);
  auto& entry = plans[{kind, n}];
  if (!entry) {
    double* real = fftw_alloc_real(static_cast<std::size_t>(n));
    fftw_complex* spectrum = fftw_alloc_complex(static_cast<std::size_t>(n / 2 + 1));
    const unsigned flags = FFTW_ESTIMATE | FFTW_UNALIGNED;
    entry = kind == PlanKind::RealToComplex ? fftw_plan_dft_r2c_1d(n, real, spectrum, flags)
                                            : fftw_plan_dft_c2r_1d(n, spectrum, real, flags);
    fftw_free(real);
    fftw_free(spectrum);
    if (!entry) throw NumericalError("FFTW could not plan a transform of size " + std::to_string(n));
  }
  return entry;
}

/// Per-thread scratch buffers, grown as needed.
struct Scratch {
  std::vector<double> a, b, c;
  std::vector<std::complex<double>> spectrum;  // layout-compatible with fftw_complex
  fftw_complex* spectrum_data() { return reinterpret_cast<fftw_complex*>(spectrum.data()); }
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

AzimuthRotationSearch::AzimuthRotationSearch(int rings, int coarse_bins, int fine_per_coarse)
    : rings_(rings),
      coarse_(coarse_bins),
      per_(fine_per_coarse),
      fine_(coarse_bins * fine_per_coarse),
      half_(coarse_bins * fine_per_coarse / 2 + 1) {
  if (rings < 1 || coarse_bins < 1 || fine_per_coarse < 1)
    throw NumericalError("azimuth rotation search: rings, coarse bins and fine bins per coarse bin must be positive");
  box_re_.resize(half_);
  box_im_.resize(half_);
  for (int k = 0; k < half_; ++k) {
    double re = 0.0, im = 0.0;
    for (int j = 0; j < per_; ++j) {
      const double angle = -2.0 * M_PI * static_cast<double>((static_cast<long>(j) * k) % fine_) / fine_;
      re += std::cos(angle);
      im += std::sin(angle);
    }
    box_re_[k] = re;
    box_im_[k] = im;
  }
  r2c_fine_ = plan(PlanKind::RealToComplex, fine_);
  c2r_fine_ = plan(PlanKind::ComplexToReal, fine_);
  r2c_coarse_ = plan(PlanKind::RealToComplex, coarse_);
  c2r_coarse_ = plan(PlanKind::ComplexToReal, coarse_);
}

Eigen::Index AzimuthRotationSearch::target_size() const { return static_cast<Eigen::Index>(rings_) * 2 * half_ + per_; }

Eigen::Index AzimuthRotationSearch::query_size() const { return static_cast<Eigen::Index>(rings_) * 2 * coarse_ + 1; }

void AzimuthRotationSearch::make_target(const double* fine, double* target) const {
  Scratch& s = scratch();
  s.spectrum.resize(static_cast<std::size_t>(half_));
  s.a.resize(static_cast<std::size_t>(fine_));
  for (int r = 0; r < rings_; ++r) {
    const double* ring = fine + static_cast<std::ptrdiff_t>(r) * fine_;
    std::copy(ring, ring + fine_, s.a.begin());  // FFTW may not take a const input
    fftw_execute_dft_r2c(static_cast<fftw_plan>(r2c_fine_), s.a.data(), s.spectrum_data());
    double* re = target + static_cast<std::ptrdiff_t>(r) * 2 * half_;
    double* im = re + half_;
    for (int k = 0; k < half_; ++k) {
      re[k] = s.spectrum[static_cast<std::size_t>(k)].real();
      im[k] = s.spectrum[static_cast<std::size_t>(k)].imag();
    }
  }
  // ||R F_s||^2 for s = 0 .. f-1 from cyclic window sums W[n] = sum_{j<f} F[n + j]:
  // (R F_s)[m] = W[f m - s].
  double* norms = target + static_cast<std::ptrdiff_t>(rings_) * 2 * half_;
  std::fill(norms, norms + per_, 0.0);
  s.b.resize(static_cast<std::size_t>(fine_));
  for (int r = 0; r < rings_; ++r) {
    const double* ring = fine + static_cast<std::ptrdiff_t>(r) * fine_;
    double window = 0.0;
    for (int j = 0; j < per_; ++j) window += ring[j];
    for (int n = 0; n < fine_; ++n) {
      s.b[static_cast<std::size_t>(n)] = window;
      window += ring[(n + per_) % fine_] - ring[n];
    }
    for (int shift = 0; shift < per_; ++shift)
      for (int m = 0; m < coarse_; ++m) {
        const double w = s.b[static_cast<std::size_t>((m * per_ - shift + fine_) % fine_)];
        norms[shift] += w * w;
      }
  }
}

void AzimuthRotationSearch::make_query(const double* coarse, double* query) const {
  Scratch& s = scratch();
  const int coarse_half = coarse_ / 2 + 1;
  s.spectrum.resize(static_cast<std::size_t>(coarse_half));
  s.a.resize(static_cast<std::size_t>(coarse_));
  double norm = 0.0;
  for (int r = 0; r < rings_; ++r) {
    const double* ring = coarse + static_cast<std::ptrdiff_t>(r) * coarse_;
    std::copy(ring, ring + coarse_, s.a.begin());
    for (int m = 0; m < coarse_; ++m) norm += ring[m] * ring[m];
    fftw_execute_dft_r2c(static_cast<fftw_plan>(r2c_coarse_), s.a.data(), s.spectrum_data());
    double* re = query + static_cast<std::ptrdiff_t>(r) * 2 * coarse_;
    double* im = re + coarse_;
    for (int j = 0; j < coarse_; ++j) {
      // All M frequencies, the upper ones from Hermitian symmetry, so that the pair loop can
      // index k mod M directly.
      const bool lower = j < coarse_half;
      const auto& c = s.spectrum[static_cast<std::size_t>(lower ? j : coarse_ - j)];
      re[j] = c.real();
      im[j] = lower ? c.imag() : -c.imag();
    }
  }
  query[static_cast<std::ptrdiff_t>(rings_) * 2 * coarse_] = norm;
}

double AzimuthRotationSearch::min_squared_distance(const double* query, const double* target, int* best_shift) const {
  Scratch& s = scratch();
  s.a.assign(static_cast<std::size_t>(half_), 0.0);
  s.b.assign(static_cast<std::size_t>(half_), 0.0);
  double* acc_re = s.a.data();
  double* acc_im = s.b.data();
  // sum over rings of DFT_M(C)[k mod M] conj(DFT(F)[k]); separate real and imaginary runs so the
  // inner loop vectorises.
  for (int r = 0; r < rings_; ++r) {
    const double* q_re = query + static_cast<std::ptrdiff_t>(r) * 2 * coarse_;
    const double* q_im = q_re + coarse_;
    const double* t_re = target + static_cast<std::ptrdiff_t>(r) * 2 * half_;
    const double* t_im = t_re + half_;
    for (int k0 = 0; k0 < half_; k0 += coarse_) {
      const int count = std::min(coarse_, half_ - k0);
      double* a_re = acc_re + k0;
      double* a_im = acc_im + k0;
      const double* f_re = t_re + k0;
      const double* f_im = t_im + k0;
      for (int j = 0; j < count; ++j) {
        a_re[j] += q_re[j] * f_re[j] + q_im[j] * f_im[j];
        a_im[j] += q_im[j] * f_re[j] - q_re[j] * f_im[j];
      }
    }
  }
  // Times the box spectrum B[k]; the inverse transform is then Nf x the cross-correlation.
  s.spectrum.resize(static_cast<std::size_t>(half_));
  for (int k = 0; k < half_; ++k) {
    s.spectrum[static_cast<std::size_t>(k)].real(acc_re[k] * box_re_[k] - acc_im[k] * box_im_[k]);
    s.spectrum[static_cast<std::size_t>(k)].imag(acc_re[k] * box_im_[k] + acc_im[k] * box_re_[k]);
  }
  s.c.resize(static_cast<std::size_t>(fine_));
  fftw_execute_dft_c2r(static_cast<fftw_plan>(c2r_fine_), s.spectrum_data(), s.c.data());
  const double query_norm = query[static_cast<std::ptrdiff_t>(rings_) * 2 * coarse_];
  const double* norms = target + static_cast<std::ptrdiff_t>(rings_) * 2 * half_;
  const double scale = 2.0 / fine_;
  double best = std::numeric_limits<double>::infinity();
  int arg = 0;
  for (int shift = 0; shift < fine_; ++shift) {
    const double d2 = query_norm + norms[shift % per_] - scale * s.c[static_cast<std::size_t>(shift)];
    if (d2 < best) best = d2, arg = shift;
  }
  if (best_shift) *best_shift = arg;
  return std::max(0.0, best);
}

double AzimuthRotationSearch::min_squared_distance_brute_force(const double* coarse, const double* fine,
                                                               int* best_shift) const {
  // Window sums W[n] = sum_{j<f} F[n + j] of every ring, so that re-binning a shifted ring is a
  // lookup: (R F_s)[m] = W[f m - s].
  Scratch& s = scratch();
  s.a.resize(static_cast<std::size_t>(rings_) * static_cast<std::size_t>(fine_));
  for (int r = 0; r < rings_; ++r) {
    const double* ring = fine + static_cast<std::ptrdiff_t>(r) * fine_;
    double* w = s.a.data() + static_cast<std::ptrdiff_t>(r) * fine_;
    for (int n = 0; n < fine_; ++n) {
      double sum = 0.0;
      for (int j = 0; j < per_; ++j) sum += ring[(n + j) % fine_];
      w[n] = sum;
    }
  }
  double best = std::numeric_limits<double>::infinity();
  int arg = 0;
  for (int shift = 0; shift < fine_; ++shift) {
    double d2 = 0.0;
    for (int r = 0; r < rings_; ++r) {
      const double* c = coarse + static_cast<std::ptrdiff_t>(r) * coarse_;
      const double* w = s.a.data() + static_cast<std::ptrdiff_t>(r) * fine_;
      for (int m = 0; m < coarse_; ++m) {
        const double d = c[m] - w[(m * per_ - shift + fine_) % fine_];
        d2 += d * d;
      }
    }
    if (d2 < best) best = d2, arg = shift;
  }
  if (best_shift) *best_shift = arg;
  return best;
}

void AzimuthRotationSearch::shifted_coarse(const double* fine, int shift, double* coarse) const {
  shift = ((shift % fine_) + fine_) % fine_;
  for (int r = 0; r < rings_; ++r) {
    const double* ring = fine + static_cast<std::ptrdiff_t>(r) * fine_;
    double* out = coarse + static_cast<std::ptrdiff_t>(r) * coarse_;
    for (int m = 0; m < coarse_; ++m) {
      double sum = 0.0;
      for (int j = 0; j < per_; ++j) sum += ring[(m * per_ + j - shift + fine_) % fine_];
      out[m] = sum;
    }
  }
}

void AzimuthRotationSearch::fine_from_target(const double* target, double* fine) const {
  Scratch& s = scratch();
  s.spectrum.resize(static_cast<std::size_t>(half_));
  for (int r = 0; r < rings_; ++r) {
    const double* re = target + static_cast<std::ptrdiff_t>(r) * 2 * half_;
    const double* im = re + half_;
    for (int k = 0; k < half_; ++k) {
      s.spectrum[static_cast<std::size_t>(k)].real(re[k]);
      s.spectrum[static_cast<std::size_t>(k)].imag(im[k]);
    }
    double* out = fine + static_cast<std::ptrdiff_t>(r) * fine_;
    fftw_execute_dft_c2r(static_cast<fftw_plan>(c2r_fine_), s.spectrum_data(), out);
    for (int n = 0; n < fine_; ++n) out[n] /= fine_;
  }
}

void AzimuthRotationSearch::coarse_from_query(const double* query, double* coarse) const {
  Scratch& s = scratch();
  const int coarse_half = coarse_ / 2 + 1;
  s.spectrum.resize(static_cast<std::size_t>(coarse_half));
  for (int r = 0; r < rings_; ++r) {
    const double* re = query + static_cast<std::ptrdiff_t>(r) * 2 * coarse_;
    const double* im = re + coarse_;
    for (int j = 0; j < coarse_half; ++j) {
      s.spectrum[static_cast<std::size_t>(j)].real(re[j]);
      s.spectrum[static_cast<std::size_t>(j)].imag(im[j]);
    }
    double* out = coarse + static_cast<std::ptrdiff_t>(r) * coarse_;
    fftw_execute_dft_c2r(static_cast<fftw_plan>(c2r_coarse_), s.spectrum_data(), out);
    for (int m = 0; m < coarse_; ++m) out[m] /= coarse_;
  }
}

const AzimuthRotationSearch& azimuth_rotation_search(int rings, int coarse_bins, int fine_per_coarse) {
  // One object per layout and thread, never replaced or freed while the thread lives: a caller
  // may hold the reference across nested parallel work, during which this thread runs other
  // tasks that ask for other layouts (a run has a handful of layouts, so the map stays small).
  thread_local std::map<std::array<int, 3>, std::unique_ptr<AzimuthRotationSearch>> searches;
  std::unique_ptr<AzimuthRotationSearch>& search = searches[{rings, coarse_bins, fine_per_coarse}];
  if (!search) search = std::make_unique<AzimuthRotationSearch>(rings, coarse_bins, fine_per_coarse);
  return *search;
}

}  // namespace seqsim
