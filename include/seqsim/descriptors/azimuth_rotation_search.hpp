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
  /// min_squared_distance() of every query against every target, into
  /// out[q * target_count + t]: the same numbers, bit for bit, as one call per pair, in less
  /// time: each target's spectra are read once for two queries, and the accumulators stay in
  /// registers while the rings go by.
  void min_squared_distances(const double* const* queries, int query_count, const double* const* targets,
                             int target_count, double* out) const;

  /// The same minimum by trying all Nf shifts one by one on the histograms themselves (the
  /// paper's loop; re-binning through cyclic window sums): the reference for tests and benchmarks.
  double min_squared_distance_brute_force(const double* coarse, const double* fine, int* best_shift = nullptr) const;

  /// Frequencies 1 .. low_frequencies() whose phases the lower bound keeps (the rest only by
  /// magnitude): 4, or fewer when M/2 is smaller.
  int low_frequencies() const { return low_; }
  /// Doubles of a frame's bound key with \p query_count queries (its tilts).
  Eigen::Index bound_key_size(int query_count) const;
  /// A frame's bound key from its target data and \p query_count query data:
  /// - for k = 0 and k = low_frequencies() + 1 .. M/2, per ring, the interval of the coarse
  ///   magnitude |DFT_M(C)[k]| over the queries, and of |DFT_M(R F_s)[k]| over the f sub-bin
  ///   shifts s = 0 .. f-1;
  /// - for k = 1 .. low_frequencies(), the complex DFT_M(C)[k] of each query and DFT_M(R F_s)[k]
  ///   of each sub-bin shift, per ring (with their squared norms);
  /// every coefficient times sqrt(w_k / M) (w_k = 1 for k = 0 and M/2, else 2: the frequencies
  /// above M/2 mirror those below). Layout in the source.
  void make_bound_key(const double* target, const double* const* queries, int query_count, double* key) const;
  /// A lower bound of the smaller of min_squared_distance(query of A, target of B) and
  /// min_squared_distance(query of B, target of A), over every query of each, from their keys
  /// (made with \p queries_a and \p queries_b queries).
  ///
  /// Why it holds: write a shift as s = s' + f m (0 <= s' < f). Shifting by f m fine bins shifts
  /// each coarse ring of R F_s' cyclically by m bins, which multiplies its DFT coefficient k by
  /// e^{-2 pi i k m / M}. By Parseval, summed over rings,
  ///     || C - R F_s ||^2 = sum_k (w_k / M) |C^[k] - (R F_s')^[k] e^{-2 pi i k m / M}|^2.
  /// For k in 1 .. low_frequencies() the term is evaluated exactly, minimised over s' and m
  /// together (a cross-spectrum over rings per s', then M shifts); for the other k the triangle
  /// inequality bounds it below by (|C^[k]| - |(R F_s')^[k]|)^2, and a magnitude lies in its
  /// interval, so by the squared gap between the two intervals, whatever s. The minimum of a sum
  /// is at least the sum of the minima. Costs rings x (M/2 + 1) + f x rings x low_frequencies()
  /// multiply-adds per direction and query, against rings x (Nf/2 + 1) complex multiply-adds and
  /// an inverse FFT of Nf points for the search itself. See docs/output-formats.md, "Nearest
  /// neighbours".
  double squared_distance_lower_bound(const double* key_a, int queries_a, const double* key_b, int queries_b) const;

  /// R F_s: the coarse histogram of \p fine shifted by \p shift fine bins (rings x M).
  void shifted_coarse(const double* fine, int shift, double* coarse) const;
  /// The fine histogram (rings x Nf) back from target data, by inverse FFT.
  void fine_from_target(const double* target, double* fine) const;
  /// The coarse histogram (rings x M) back from query data, by inverse FFT.
  void coarse_from_query(const double* query, double* coarse) const;

 private:
  /// half_ rounded up to whole vector registers.
  Eigen::Index padded_half() const;
  /// The cross spectra sum_rings DFT_M(C_q)[k mod M] conj(DFT(F)[k]), k < half_, of \p count
  /// queries against one target into \p x: per query, padded_half() real parts, then as many
  /// imaginary parts.
  void cross_spectra(const double* const* queries, int count, const double* target, double* x) const;
  /// min over shifts of || C - R F_s ||^2 from one pair's cross spectrum (as cross_spectra wrote it).
  double minimum_from_cross_spectrum(const double* x, const double* query, const double* target, int* best_shift) const;

  int rings_, coarse_, per_, fine_, half_;  // half_ = Nf/2 + 1 stored frequencies
  int low_;                                 // frequencies the bound keeps phases of
  Eigen::MatrixXd shift_cos_, shift_sin_;   // M x low_: cos and sin of 2 pi k m / M, k = 1 .. low_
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
