#include "seqsim/descriptors/azimuth_rotation_search.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <complex>
#include <cstring>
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
  std::vector<double> a, b, c, x;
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
      half_(coarse_bins * fine_per_coarse / 2 + 1),
      low_(std::min(4, coarse_bins / 2)) {
  if (rings < 1 || coarse_bins < 1 || fine_per_coarse < 1)
    throw NumericalError("azimuth rotation search: rings, coarse bins and fine bins per coarse bin must be positive");
  shift_cos_.resize(coarse_bins, low_);
  shift_sin_.resize(coarse_bins, low_);
  for (int m = 0; m < coarse_bins; ++m)
    for (int k = 1; k <= low_; ++k) {
      const double angle = 2.0 * M_PI * static_cast<double>((static_cast<long>(k) * m) % coarse_bins) / coarse_bins;
      shift_cos_(m, k - 1) = std::cos(angle);
      shift_sin_(m, k - 1) = std::sin(angle);
    }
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

namespace {

/// Eight doubles, one AVX-512 register (two AVX ones, four SSE ones: GCC lowers the type to what
/// the target has). Each lane is computed on its own, so a lane's value does not depend on the
/// other lanes, on how many queries are accumulated together, or on the vector width.
constexpr int lanes = 8;
typedef double Lanes __attribute__((vector_size(lanes * sizeof(double))));

inline Lanes load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }

/// Queries accumulated together against one target, and target chunks of one coarse chunk at
/// a time: G x R x 2 accumulators stay in registers while the rings go by (R = 5 for one or two
/// queries, 3 for three: the fastest on the development machine, docs/benchmarks.md).
constexpr int query_group = 3;
constexpr int repeats_for(int group) { return group >= 3 ? 3 : 5; }

/// The cross spectra X_g[k] += sum over rings of DFT_M(C_g)[k mod M] conj(DFT(F)[k]) of G
/// queries against one target, for the R chunks k = p0 + M (t0 + t) + 0 .. lanes-1, t < R, per
/// ring: re += qr tr, re += qi ti, im += qi tr, im -= qr ti, in that order.
/// \p x: per query, re[padded] then im[padded]. Requires lanes | M.
template <int G, int R>
void accumulate(const double* const* queries, const double* target, int rings, int coarse, int half, int p0, int t0,
                double* x, std::ptrdiff_t x_stride) {
  Lanes re[G][R] = {}, im[G][R] = {};
  for (int r = 0; r < rings; ++r) {
    const double* t_re = target + static_cast<std::ptrdiff_t>(r) * 2 * half;
    const double* t_im = t_re + half;
    Lanes qa[G], qb[G];
    for (int g = 0; g < G; ++g) {
      const double* q = queries[g] + static_cast<std::ptrdiff_t>(r) * 2 * coarse;
      qa[g] = load(q + p0);
      qb[g] = load(q + coarse + p0);
    }
    for (int t = 0; t < R; ++t) {
      const int k0 = p0 + coarse * (t0 + t);
      const Lanes tc = load(t_re + k0), td = load(t_im + k0);
      for (int g = 0; g < G; ++g) {
        re[g][t] = re[g][t] + qa[g] * tc;
        re[g][t] = re[g][t] + qb[g] * td;
        im[g][t] = im[g][t] + qb[g] * tc;
        im[g][t] = im[g][t] - qa[g] * td;
      }
    }
  }
  for (int g = 0; g < G; ++g)
    for (int t = 0; t < R; ++t) {
      const int k0 = p0 + coarse * (t0 + t);
      store(x + g * x_stride + k0, re[g][t]);
      store(x + g * x_stride + x_stride / 2 + k0, im[g][t]);
    }
}

template <int G>
void accumulate_repeats(int repeats, const double* const* queries, const double* target, int rings, int coarse,
                        int half, int p0, int t0, double* x, std::ptrdiff_t x_stride) {
  switch (repeats) {
    case 1: return accumulate<G, 1>(queries, target, rings, coarse, half, p0, t0, x, x_stride);
    case 2: return accumulate<G, 2>(queries, target, rings, coarse, half, p0, t0, x, x_stride);
    case 3: return accumulate<G, 3>(queries, target, rings, coarse, half, p0, t0, x, x_stride);
    case 4: return accumulate<G, 4>(queries, target, rings, coarse, half, p0, t0, x, x_stride);
    default: return accumulate<G, 5>(queries, target, rings, coarse, half, p0, t0, x, x_stride);
  }
}

}  // namespace

Eigen::Index AzimuthRotationSearch::padded_half() const { return (half_ + lanes - 1) / lanes * lanes; }

void AzimuthRotationSearch::cross_spectra(const double* const* queries, int count, const double* target,
                                          double* x) const {
  const std::ptrdiff_t stride = 2 * padded_half();
  // A chunk may run up to lanes - 1 numbers past a ring's half_: into the next run, or past the
  // last ring into the f norms that follow. When they are fewer, a padded copy is read instead.
  const int overrun = static_cast<int>(padded_half()) - half_;
  Scratch& s = scratch();
  if (overrun > per_) {
    s.c.assign(static_cast<std::size_t>(target_size() + lanes), 0.0);
    std::copy(target, target + target_size(), s.c.begin());
    target = s.c.data();
  }
  if (coarse_ % lanes == 0) {
    for (int q0 = 0; q0 < count; q0 += query_group) {
      const int group = std::min(query_group, count - q0);
      for (int p0 = 0; p0 < coarse_; p0 += lanes)
        // Chunks k0 = p0 + M t below half_ (the last may be partial: its extra lanes are not used).
        for (int t0 = 0; p0 + coarse_ * t0 < half_; t0 += repeats_for(group)) {
          int repeats = 0;
          while (repeats < repeats_for(group) && p0 + coarse_ * (t0 + repeats) < half_) ++repeats;
          double* out = x + q0 * stride;
          switch (group) {
            case 3: accumulate_repeats<3>(repeats, queries + q0, target, rings_, coarse_, half_, p0, t0, out, stride); break;
            case 2: accumulate_repeats<2>(repeats, queries + q0, target, rings_, coarse_, half_, p0, t0, out, stride); break;
            default: accumulate_repeats<1>(repeats, queries + q0, target, rings_, coarse_, half_, p0, t0, out, stride);
          }
        }
    }
    return;
  }
  // Any other M: lane by lane, in the same order per number.
  for (int q = 0; q < count; ++q) {
    double* re = x + q * stride;
    double* im = re + stride / 2;
    std::fill(re, re + stride, 0.0);
    for (int r = 0; r < rings_; ++r) {
      const double* q_re = queries[q] + static_cast<std::ptrdiff_t>(r) * 2 * coarse_;
      const double* q_im = q_re + coarse_;
      const double* t_re = target + static_cast<std::ptrdiff_t>(r) * 2 * half_;
      const double* t_im = t_re + half_;
      for (int k = 0; k < half_; ++k) {
        const double qa = q_re[k % coarse_], qb = q_im[k % coarse_];
        re[k] = re[k] + qa * t_re[k];
        re[k] = re[k] + qb * t_im[k];
        im[k] = im[k] + qb * t_re[k];
        im[k] = im[k] - qa * t_im[k];
      }
    }
  }
}

double AzimuthRotationSearch::minimum_from_cross_spectrum(const double* x, const double* query, const double* target,
                                                          int* best_shift) const {
  Scratch& s = scratch();
  const double* acc_re = x;
  const double* acc_im = x + padded_half();
  // Times the box spectrum B[k]; the inverse transform is then Nf x the cross-correlation.
  s.spectrum.resize(static_cast<std::size_t>(half_));
  for (int k = 0; k < half_; ++k) {
    s.spectrum[static_cast<std::size_t>(k)].real(acc_re[k] * box_re_[k] - acc_im[k] * box_im_[k]);
    s.spectrum[static_cast<std::size_t>(k)].imag(acc_re[k] * box_im_[k] + acc_im[k] * box_re_[k]);
  }
  s.b.resize(static_cast<std::size_t>(fine_));
  fftw_execute_dft_c2r(static_cast<fftw_plan>(c2r_fine_), s.spectrum_data(), s.b.data());
  const double query_norm = query[static_cast<std::ptrdiff_t>(rings_) * 2 * coarse_];
  const double* norms = target + static_cast<std::ptrdiff_t>(rings_) * 2 * half_;
  const double scale = 2.0 / fine_;
  double best = std::numeric_limits<double>::infinity();
  int arg = 0;
  for (int shift = 0; shift < fine_; ++shift) {
    const double d2 = query_norm + norms[shift % per_] - scale * s.b[static_cast<std::size_t>(shift)];
    if (d2 < best) best = d2, arg = shift;
  }
  if (best_shift) *best_shift = arg;
  return std::max(0.0, best);
}

double AzimuthRotationSearch::min_squared_distance(const double* query, const double* target, int* best_shift) const {
  Scratch& s = scratch();
  s.a.resize(static_cast<std::size_t>(2 * padded_half()));
  cross_spectra(&query, 1, target, s.a.data());
  return minimum_from_cross_spectrum(s.a.data(), query, target, best_shift);
}

void AzimuthRotationSearch::min_squared_distances(const double* const* queries, int query_count,
                                                  const double* const* targets, int target_count, double* out) const {
  Scratch& s = scratch();
  const std::size_t stride = static_cast<std::size_t>(2 * padded_half());
  std::vector<double>& x = s.x;
  x.resize(stride * static_cast<std::size_t>(query_count));
  for (int t = 0; t < target_count; ++t) {
    cross_spectra(queries, query_count, targets[t], x.data());
    for (int q = 0; q < query_count; ++q)
      out[static_cast<std::ptrdiff_t>(q) * target_count + t] =
          minimum_from_cross_spectrum(x.data() + stride * static_cast<std::size_t>(q), queries[q], targets[t], nullptr);
  }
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

namespace {

/// sqrt(w_k / M): the weight that turns a sum over k <= M/2 of squared coefficients into the
/// squared norm of the ring (Parseval, the mirrored frequencies counted twice).
double frequency_weight(int k, int coarse) {
  const bool single = k == 0 || 2 * k == coarse;  // its own mirror
  return std::sqrt((single ? 1.0 : 2.0) / coarse);
}

}  // namespace

// Bound key layout, in doubles (every coefficient times frequency_weight):
//   magnitude intervals of the frequencies whose phases are not kept (k = 0 and k > low_), each
//   block rings x (bins - low_), ring-major: query lo, query hi, target lo, target hi;
//   then per query: ||kept part||^2, and for k = 1 .. low_ the real parts over rings, then the
//   imaginary parts over rings; then the same per sub-bin shift of the target.
// Runs over rings per frequency, so that the pair loop is a few dot products that vectorise.

Eigen::Index AzimuthRotationSearch::bound_key_size(int query_count) const {
  const Eigen::Index magnitudes = static_cast<Eigen::Index>(rings_) * (coarse_ / 2 + 1 - low_);
  const Eigen::Index spectrum = 1 + 2 * static_cast<Eigen::Index>(low_) * rings_;
  return 4 * magnitudes + (query_count + per_) * spectrum;
}

void AzimuthRotationSearch::make_bound_key(const double* target, const double* const* queries, int query_count,
                                           double* key) const {
  if (query_count < 1) throw NumericalError("azimuth rotation search: a bound key needs at least one query");
  const int bins = coarse_ / 2 + 1;
  const int unkept = bins - low_;
  const std::ptrdiff_t block = static_cast<std::ptrdiff_t>(rings_) * unkept;
  const std::ptrdiff_t spectrum = 1 + 2 * static_cast<std::ptrdiff_t>(low_) * rings_;
  double* query_lo = key;
  double* query_hi = key + block;
  double* target_lo = key + 2 * block;
  double* target_hi = key + 3 * block;
  double* query_kept = key + 4 * block;
  double* target_kept = query_kept + query_count * spectrum;
  std::fill(query_lo, query_lo + block, std::numeric_limits<double>::infinity());
  std::fill(query_hi, query_hi + block, 0.0);
  std::fill(target_lo, target_lo + block, std::numeric_limits<double>::infinity());
  std::fill(target_hi, target_hi + block, 0.0);
  // Adds coefficient k (weighted) of ring r to the intervals or the kept spectrum at `kept`.
  const auto add = [&](int r, int k, std::complex<double> c, double* lo, double* hi, double* kept) {
    c *= frequency_weight(k, coarse_);
    if (k >= 1 && k <= low_) {
      double* re = kept + 1 + static_cast<std::ptrdiff_t>(2 * (k - 1)) * rings_;
      re[r] = c.real();
      re[rings_ + r] = c.imag();
      kept[0] += std::norm(c);
      return;
    }
    const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(r) * unkept + (k == 0 ? 0 : k - low_);
    lo[at] = std::min(lo[at], std::abs(c));
    hi[at] = std::max(hi[at], std::abs(c));
  };
  for (int t = 0; t < query_count; ++t) {
    double* kept = query_kept + t * spectrum;
    kept[0] = 0.0;
    for (int r = 0; r < rings_; ++r) {
      const double* re = queries[t] + static_cast<std::ptrdiff_t>(r) * 2 * coarse_;
      const double* im = re + coarse_;
      for (int k = 0; k < bins; ++k) add(r, k, {re[k], im[k]}, query_lo, query_hi, kept);
    }
  }
  // The target's coarse rings at each sub-bin shift, from its fine histogram.
  std::vector<double> fine(static_cast<std::size_t>(rings_) * static_cast<std::size_t>(fine_));
  std::vector<double> coarse(static_cast<std::size_t>(rings_) * static_cast<std::size_t>(coarse_));
  fine_from_target(target, fine.data());
  Scratch& s = scratch();
  for (int shift = 0; shift < per_; ++shift) {
    double* kept = target_kept + shift * spectrum;
    kept[0] = 0.0;
    shifted_coarse(fine.data(), shift, coarse.data());
    s.spectrum.resize(static_cast<std::size_t>(bins));
    s.a.resize(static_cast<std::size_t>(coarse_));
    for (int r = 0; r < rings_; ++r) {
      const double* ring = coarse.data() + static_cast<std::ptrdiff_t>(r) * coarse_;
      std::copy(ring, ring + coarse_, s.a.begin());
      fftw_execute_dft_r2c(static_cast<fftw_plan>(r2c_coarse_), s.a.data(), s.spectrum_data());
      for (int k = 0; k < bins; ++k) add(r, k, s.spectrum[static_cast<std::size_t>(k)], target_lo, target_hi, kept);
    }
  }
}

double AzimuthRotationSearch::squared_distance_lower_bound(const double* key_a, int queries_a, const double* key_b,
                                                           int queries_b) const {
  const std::ptrdiff_t block = static_cast<std::ptrdiff_t>(rings_) * (coarse_ / 2 + 1 - low_);
  const std::ptrdiff_t spectrum = 1 + 2 * static_cast<std::ptrdiff_t>(low_) * rings_;
  const int rings = rings_;
  // The frequencies whose phases are not kept: the squared gap between the query's interval
  // [lo1, hi1] and the target's [lo2, hi2], max(0, lo2 - hi1, lo1 - hi2).
  // (Eigen's reductions, which use several accumulators: a plain loop adding into one double
  // cannot be vectorised without reordering the sum, and is several times slower.)
  using Run = Eigen::Map<const Eigen::ArrayXd>;
  const auto magnitude_part = [block](const double* query, const double* target) {
    const Run q_lo(query, block), q_hi(query + block, block);
    const Run t_lo(target + 2 * block, block), t_hi(target + 3 * block, block);
    return (t_lo - q_hi).max(q_lo - t_hi).max(0.0).square().sum();
  };
  const auto dot = [rings](const double* x, const double* y) {
    return Eigen::Map<const Eigen::VectorXd>(x, rings).dot(Eigen::Map<const Eigen::VectorXd>(y, rings));
  };
  // Frequencies 1 .. low_, exactly: the minimum over queries, sub-bin shifts s' and coarse shifts
  // m of ||C_kept||^2 + ||G_kept||^2 - 2 sum_k Re(X_k e^{2 pi i k m / M}),
  // X_k = sum_rings C^[k] conj(G^[k]).
  const auto kept_part = [&](const double* queries, int query_count, const double* shifts) {
    double x_re[8], x_im[8];  // low_ <= 4
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < query_count; ++t) {
      const double* c = queries + t * spectrum;
      for (int shift = 0; shift < per_; ++shift) {
        const double* g = shifts + shift * spectrum;
        for (int k = 0; k < low_; ++k) {
          const double* c_re = c + 1 + static_cast<std::ptrdiff_t>(2 * k) * rings;
          const double* c_im = c_re + rings;
          const double* g_re = g + 1 + static_cast<std::ptrdiff_t>(2 * k) * rings;
          const double* g_im = g_re + rings;
          x_re[k] = dot(c_re, g_re) + dot(c_im, g_im);
          x_im[k] = dot(c_im, g_re) - dot(c_re, g_im);
        }
        for (int m = 0; m < coarse_; ++m) {
          double correlation = 0.0;
          for (int k = 0; k < low_; ++k) correlation += x_re[k] * shift_cos_(m, k) - x_im[k] * shift_sin_(m, k);
          best = std::min(best, c[0] + g[0] - 2.0 * correlation);
        }
      }
    }
    return std::max(0.0, best);
  };
  const double* kept_a = key_a + 4 * block;
  const double* kept_b = key_b + 4 * block;
  const double ab = magnitude_part(key_a, key_b) + kept_part(kept_a, queries_a, kept_b + queries_b * spectrum);
  const double ba = magnitude_part(key_b, key_a) + kept_part(kept_b, queries_b, kept_a + queries_a * spectrum);
  return std::min(ab, ba);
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
