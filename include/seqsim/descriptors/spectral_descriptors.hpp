#pragma once
/// \file
/// The spectral family: per-vertex HKS, SIHKS, WKS or IWKS on the Laplace-Beltrami operator (LBO)
/// or the kinetic one (KLBO), turned into one vector per frame by a Fisher Vector or Super Vector
/// over a GMM dictionary, or by the area-weighted mean and standard deviation (moments). Names:
/// OPERATOR-SIGNATURE-ENCODING, e.g. `klbo-iwks-fv`, `lbo-wks-sv`, `lbo-hks-moments` (24 in all).
///
/// Source: "Curvature-based spectral signatures for non-rigid shape retrieval" (the KLBO-IWKS
/// paper, ../shared/papers), sections 3 to 5 and its settings; the
/// signatures' own papers are cited in spectral_signatures.hpp, the encodings' in
/// gaussian_mixture.hpp. See docs/descriptors-spectral.md.
///
/// Per frame, through FrameContext::product, every spectral descriptor of a frame shares one
/// Laplacian, one curvature estimate and one eigen solve per operator, and FV / SV / moments of one
/// signature share the signature.
///
/// Run-level data come from the run's first frame (RunContext::first_frame), computed once per
/// run (RunContext::product) and shared by all frames and descriptors, so that each frame's vector is computable alone
/// in the streaming pipeline:
/// - the sample grid (times or energies) from the first frame's spectrum when run_grid is true, so
///   that all frames are sampled at the same scales (0: each frame's own spectrum, the paper's
///   per-shape choice);
/// - the GMM dictionary, fitted on a seeded sample of at most dictionary_samples of the first
///   frame's per-vertex signatures (the paper fits it on its dataset's first 29 models; a
///   streaming run knows only its first frame when the others arrive). Memory: the first mesh,
///   its eigenbases (#V x k doubles per operator) and dictionary_samples x D doubles while fitting.
/// A dictionary may instead be given explicitly (SpectralDictionaryUser::set_dictionary), e.g.
/// one learned with learn_spectral_dictionary() from a chosen list of frames.

#include <memory>

#include "seqsim/descriptors/family.hpp"
#include <string>
#include <vector>

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/gaussian_mixture.hpp"
#include "seqsim/descriptors/spectral_signatures.hpp"
#include "seqsim/geometry/curvature.hpp"
#include "seqsim/geometry/eigen_solver.hpp"
#include "seqsim/geometry/laplacian.hpp"

namespace seqsim {

enum class SpectralOperator { LBO, KLBO };
enum class SpectralSignature { HKS, SIHKS, WKS, IWKS };
/// Moments: the area-weighted mean and standard deviation of each dimension (2D values). The mean
/// alone would be degenerate for the LBO wave kernels: sum_x A_x WKS(x, e) = 1 for every energy.
enum class SpectralEncoding { FisherVector, SuperVector, Moments };

/// Every setting of the family, with the defaults and their sources. Each descriptor exposes (as
/// --param) only the fields it uses.
struct SpectralSettings {
  /// Eigenpairs k. Paper: 300. Default 100, from the measured cost and accuracy (see
  /// docs/descriptors-spectral.md, "Choice of k").
  int eigenpairs = 100;
  /// KLBO: K = max(epsilon, s H) (paper eq. 22: epsilon = 1e-8).
  double kinetic_epsilon = 1e-8;
  /// Times (HKS, SIHKS) or energies (WKS, IWKS) sampled: paper settings, 100.
  int samples = 100;
  /// SIHKS: frequencies kept after the Fourier transform (paper settings: the first 15).
  int frequencies = 15;
  /// WKS: Gaussian width in units of the energy step (Aubry et al.; paper settings: wksvar = 6).
  double wks_variance = 6.0;
  /// IWKS: width in units of the cube-root energy step (paper: iwksvar 2.5 to 5 by benchmark;
  /// 5 for SHREC'10 and the relief benchmark).
  double iwks_variance = 5.0;
  /// IWKS: the desired mean of the curvature term (paper eq. 27; settings m = 0.5 for three of
  /// its four benchmarks, and figure 5).
  double beta = 0.5;
  /// true: sample times / energies from the run's first frame's spectrum (same scales for every
  /// frame); false: from each frame's own spectrum (the paper's per-shape grid).
  bool run_grid = true;
  /// true: each vertex weighs its Voronoi area in encodings and dictionary (a surface average,
  /// independent of tessellation density); false: every vertex weighs the same (the paper's 1/T).
  bool area_weighted = true;
  /// GMM components K (paper settings: 38).
  int components = 38;
  /// EM iterations, a fixed count: a stopping threshold would make the dictionary jump with the
  /// iteration at which the gain crosses it (see docs/descriptors-spectral.md).
  int em_iterations = 100;
  /// Per-vertex signatures of the first frame the dictionary is fitted on (seeded sample).
  int dictionary_samples = 10000;
  /// Seed of the dictionary sample and of the k-means++ initialisation.
  int dictionary_seed = 1;
  /// FV: true = power and L2 normalisation (Perronnin et al.'s "improved" Fisher vector); false = the
  /// raw eqs. 31 to 33. Default false: the FV is the gradient of the log-likelihood, which vanishes
  /// on the data the GMM was fitted to, so with a first-frame dictionary the first frame's FV is
  /// ~0 and frames near it small: L2 normalisation turns them into noise directions.
  bool improved = false;
  /// SV: s of eq. 34, in units of the dictionary's mean standard deviation (so it balances the
  /// u_k whatever the signature's scale).
  double sv_mass_weight = 1.0;
  /// SV: L2 normalisation of the vector.
  bool sv_normalize = true;
};

/// The per-vertex signatures a descriptor encodes: #V x D, scaled as the family uses them (HKS,
/// WKS and the wave part of the IWKS multiplied by the total mass sum(B), which makes them
/// dimensionless: unchanged by a uniform scaling of the run), the grid given by \p range.
/// Computed once per frame and key through FrameContext::product.
const Eigen::MatrixXd& frame_signature(const FrameContext& frame, SpectralOperator op, SpectralSignature signature,
                                       const SpectralSettings& settings, const SpectralRange& range);

/// Shared per-frame intermediates (FrameContext::product), for this family and any other user
/// (the template family may take a frame's eigenbasis from here).
const CotanLaplacian& frame_laplacian(const FrameContext& frame);
const PrincipalCurvatures& frame_curvatures(const FrameContext& frame);
/// The eigenbasis of the LBO, or of the KLBO with K = kinetic_density(H, area, epsilon).
const OperatorEigenbasis& frame_eigenbasis(const FrameContext& frame, SpectralOperator op, int eigenpairs,
                                           double kinetic_epsilon = 1e-8);

/// Implemented by the FV and SV descriptors: a dictionary that replaces the one learned from the
/// run's first frame. Its dimension must be the signature's (samples, or frequencies for SIHKS).
class SpectralDictionaryUser {
 public:
  virtual ~SpectralDictionaryUser() = default;
  virtual void set_dictionary(std::shared_ptr<const GaussianMixture> dictionary) = 0;
  /// The explicit dictionary, null when it is learned from the run.
  virtual std::shared_ptr<const GaussianMixture> dictionary() const = 0;
};

/// True for the descriptors of the family that encode over a dictionary (the FV and SV ones).
bool uses_spectral_dictionary(const Descriptor& descriptor);

/// A GMM dictionary for \p descriptor (an FV or SV spectral descriptor, with its parameters) from
/// the signatures of \p meshes: a seeded sample of dictionary_samples per-vertex signatures taken
/// evenly over the meshes, each signature on the grid of the first mesh when run_grid is true.
/// \throw OptionError when \p descriptor is not an FV or SV spectral descriptor.
std::shared_ptr<const GaussianMixture> learn_spectral_dictionary(const Descriptor& descriptor,
                                                                 const std::vector<TriangleSoup>& meshes);
/// learn_spectral_dictionary for several descriptors at once, result i for descriptors[i]: each
/// mesh's Laplacian, curvature, eigenbasis (per operator and k) and signatures are computed once
/// and shared by all of them. Memory: every mesh with its eigenbases (#V x k doubles per operator)
/// and signatures (#V x D per signature) until the last dictionary is fitted.
/// \throw OptionError when one of \p descriptors is not an FV or SV spectral descriptor.
std::vector<std::shared_ptr<const GaussianMixture>> learn_spectral_dictionaries(
    const std::vector<const Descriptor*>& descriptors, const std::vector<TriangleSoup>& meshes);

/// All names of the family, in registry order.
std::vector<std::string> spectral_descriptor_names();
/// A descriptor of the family by name. \throw OptionError for another name.
std::unique_ptr<Descriptor> make_spectral_descriptor(const std::string& name);

/// The family, with its --dictionary option (see family.hpp).
const DescriptorFamily& spectral_family();

}  // namespace seqsim
