#pragma once
/// \file
/// The temporal-sequence paper's comparison of spherical shape histograms up to a rotation about
/// the up axis (Huang, Hilton, Starck, IJCV 2010, section 3.3): a fine histogram is shifted in
/// 1 degree steps, re-binned to the coarse histogram and compared in L2, keeping the smallest
/// distance. Done here exactly, by FFT cross-correlation, with everything per frame precomputed.
///
/// Rotating a shape by s fine bins about the up axis shifts every ring (the azimuth bins of one
/// shell and polar bin) of its fine histogram F cyclically, F_s[n] = F[n - s]. With C_A the
/// coarse histogram of A, R the re-binning (a coarse bin sums f consecutive fine bins) and
/// U the repetition of each coarse bin f times,
///
///     || C_A - R F_s ||^2 = ||C_A||^2 + ||R F_s||^2 - 2 sum_n U C_A[n] F[n - s].
///
/// The middle term depends on s mod f only (f numbers per frame). The last is a cyclic
/// cross-correlation, summed over rings: its spectrum is sum_rings  DFT(U C_A)[k] conj(DFT(F)[k]),
/// and DFT(U C_A)[k] = DFT_M(C_A)[k mod M] B[k] with B the spectrum of a box of f fine bins and M
/// the coarse bin count. So each frame stores the rings' fine spectra (its "target" data) and its
/// coarse spectra (its "query" data) once, and one pair costs rings x (Nf/2 + 1) complex
/// multiply-adds and one inverse FFT of Nf points (FFTW), instead of Nf shifts x (re-binning +
/// L2 over the whole histogram).

#include <Eigen/Core>

namespace seqsim {

class AzimuthRotationSearch {
 public:
  /// \param rings histogram rings (shells x polar bins); \param coarse_bins azimuth bins M of the
  /// coarse histogram; \param fine_per_coarse fine bins f per coarse bin (Nf = M f fine bins).
  /// Plans FFTW transforms on first use of a size (once per process, under a lock).
  AzimuthRotationSearch(int rings, int coarse_bins, int fine_per_coarse);

  int rings() const { return rings_; }
  int coarse_bins() const { return coarse_; }
  int fine_per_coarse() const { return per_; }
  int fine_bins() const { return fine_; }

  /// Doubles of a frame's target data: rings x (Nf/2 + 1) complex fine spectra, real and imaginary
  /// parts as separate runs per ring, then the f squared norms ||R F_s||^2, s = 0 .. f-1.
  Eigen::Index target_size() const;
  /// Doubles of one query: rings x M complex coarse spectra (all M, as runs of real and imaginary
  /// parts per ring), then ||C||^2.
  Eigen::Index query_size() const;

  /// \p fine: rings x Nf fine histogram, ring-major; writes target_size() doubles.
  void make_target(const double* fine, double* target) const;
  /// \p coarse: rings x M coarse histogram, ring-major; writes query_size() doubles.
  void make_query(const double* coarse, double* query) const;

  /// min over shifts s in [0, Nf) of || C_query - R F_target,s ||^2 by FFT cross-correlation;
  /// the minimising shift goes to \p best_shift when given.
  double min_squared_distance(const double* query, const double* target, int* best_shift = nullptr) const;

  /// The same minimum by trying all Nf shifts one by one on the histograms themselves (the
  /// paper's loop; re-binning through cyclic window sums): the reference for tests and benchmarks.
  double min_squared_distance_brute_force(const double* coarse, const double* fine, int* best_shift = nullptr) const;

  /// R F_s: the coarse histogram of \p fine shifted by \p shift fine bins (rings x M).
  void shifted_coarse(const double* fine, int shift, double* coarse) const;
  /// The fine histogram (rings x Nf) back from target data, by inverse FFT.
  void fine_from_target(const double* target, double* fine) const;
  /// The coarse histogram (rings x M) back from query data, by inverse FFT.
  void coarse_from_query(const double* query, double* coarse) const;

 private:
  int rings_, coarse_, per_, fine_, half_;  // half_ = Nf/2 + 1 stored frequencies
  Eigen::VectorXd box_re_, box_im_;         // B[k], k < half_
  void* r2c_fine_;
  void* c2r_fine_;
  void* r2c_coarse_;
  void* c2r_coarse_;
};

/// A search object for this layout kept per thread (built on a thread's first request for a
/// layout), so that per-pair distance calls neither lock nor re-plan. The reference stays valid
/// for the thread's lifetime, also across nested parallel work that asks for other layouts.
const AzimuthRotationSearch& azimuth_rotation_search(int rings, int coarse_bins, int fine_per_coarse);

}  // namespace seqsim
