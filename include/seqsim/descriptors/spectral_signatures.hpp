#pragma once
/// \file
/// Per-vertex spectral signatures from an eigenbasis (geometry/eigen_solver.hpp): heat kernel
/// (HKS), scale-invariant heat kernel (SIHKS), wave kernel (WKS) and improved wave kernel (IWKS).
/// The same functions serve the Laplace-Beltrami operator and the kinetic one (KLBO): only the
/// eigenbasis differs (curvature-based spectral signatures paper, section 4, last paragraph).
///
/// - HKS: Sun, Ovsjanikov, Guibas, "A concise and provably informative multi-scale signature
///   based on heat diffusion", SGP 2009: h(x, t) = sum_k exp(-lambda_k t) phi_k(x)^2, with t
///   log-spaced over [4 ln 10 / lambda_max, 4 ln 10 / lambda_f] (lambda_f the first non-zero).
/// - SIHKS: Bronstein, Kokkinos, "Scale-invariant heat kernel signatures for non-rigid shape
///   recognition", CVPR 2010: the derivative of log h along log t, then the modulus of its
///   discrete Fourier transform, first frequencies kept.
/// - WKS: Aubry, Schlickewei, Cremers, "The wave kernel signature", ICCV 2011:
///   w(x, e) = sum_k phi_k(x)^2 exp(-(e - log lambda_k)^2 / 2 s^2) / sum_k exp(...), over
///   e in [log lambda_f, log lambda_max], s = variance x the energy step (Aubry: 6).
/// - IWKS: Limberger, Wilson 2015, as modified by the KLBO paper eqs. 25 to 28: the same with
///   cube roots of the eigenvalues for the energy scale, plus the curvature term
///   S(x) = beta c_x / mean(c), c the maximum principal curvature.
///
/// Zero eigenvalues (one per connected component) enter the HKS (the constant mode gives its
/// large-time limit 1 / area) but not the wave kernels, whose energies are logarithms or cube roots
/// of non-zero eigenvalues ("lambda_f is the first non-zero eigenvalue", paper eq. 26).

#include <Eigen/Core>

#include "seqsim/geometry/eigen_solver.hpp"

namespace seqsim {

/// The spectral range a set of signature samples is laid over: lambda_f (the first non-zero
/// eigenvalue, index zero_modes) and lambda_max (the largest computed).
struct SpectralRange {
  double first_nonzero = 0.0;
  double largest = 0.0;
};

/// \throw NumericalError when the basis has no non-zero eigenvalue.
SpectralRange spectral_range(const OperatorEigenbasis& basis);

/// \p count times log-spaced over [4 ln 10 / largest, 4 ln 10 / first_nonzero] (Sun et al. 2009, 5).
Eigen::VectorXd heat_kernel_times(const SpectralRange& range, int count);
/// \p count energies equally spaced over [log first_nonzero, log largest] (Aubry et al. 2011, 4).
Eigen::VectorXd wave_kernel_log_energies(const SpectralRange& range, int count);
/// \p count energies equally spaced over [cbrt first_nonzero, cbrt largest] (KLBO paper eq. 26).
Eigen::VectorXd improved_wave_kernel_energies(const SpectralRange& range, int count);

/// #V x T heat kernel signature at \p times.
Eigen::MatrixXd heat_kernel_signature(const OperatorEigenbasis& basis, const Eigen::VectorXd& times);

/// #V x F scale-invariant HKS: for each vertex the modulus of the DFT of the differences of
/// log h over \p times (which must be log-spaced), frequencies 0 .. F-1.
/// \pre frequencies <= times.size() - 1.
Eigen::MatrixXd scale_invariant_heat_kernel_signature(const OperatorEigenbasis& basis, const Eigen::VectorXd& times,
                                                      int frequencies);

/// The same from a heat kernel signature \p heat (#V x T, at log-spaced times) at any positive
/// scale (a constant factor cancels in the differences of logs), e.g. the HKS descriptors' own.
/// \pre 1 <= frequencies <= T - 1.
Eigen::MatrixXd scale_invariant_heat_kernel_signature(const Eigen::MatrixXd& heat, int frequencies);

/// #V x E wave kernel signature; \p energies are log energies, \p sigma the Gaussian width in them.
/// The eigenvalue term is f(lambda) = log lambda for the WKS.
Eigen::MatrixXd wave_kernel_signature(const OperatorEigenbasis& basis, const Eigen::VectorXd& log_energies,
                                      double sigma);

/// #V x E improved wave kernel signature (KLBO paper eq. 28): the wave kernel with cube-root
/// energies and width \p sigma, plus \p curvature_term (#V, S(x) of eq. 27) added to every energy.
Eigen::MatrixXd improved_wave_kernel_signature(const OperatorEigenbasis& basis, const Eigen::VectorXd& cbrt_energies,
                                               double sigma, const Eigen::VectorXd& curvature_term);

/// The scale of the curvature term: the paper's mean(c) of the maximum principal curvature c
/// (KLBO paper eq. 27) where it is positive, as on every closed surface seen from outside;
/// otherwise (an open surface whose winding makes c mostly negative, a squashed frame) the mean
/// of |c|, which exists for every surface the operator exists for and is 0 only for a flat one.
/// Means are weighted by \p weights (vertex areas: independent of how densely each part is
/// tessellated; the paper's mean over vertices is the case of equal weights).
/// \throw NumericalError when no vertex has positive weight or a curvature is not finite.
double iwks_curvature_scale(const Eigen::VectorXd& max_curvature, const Eigen::VectorXd& weights);

/// S(x) = beta c_x / scale with scale = iwks_curvature_scale(); 0 everywhere on a flat surface
/// (scale 0) and at vertices of zero weight.
Eigen::VectorXd iwks_curvature_term(const Eigen::VectorXd& max_curvature, const Eigen::VectorXd& weights, double beta);

}  // namespace seqsim
