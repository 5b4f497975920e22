#include "seqsim/descriptors/spectral_descriptors.hpp"

#include <tbb/collaborative_call_once.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <utility>

#include <sstream>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include "seqsim/io/frame_list.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"

namespace seqsim {
namespace {

/// Exact text of a double for cache keys.
std::string key_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%a", x);
  return buffer;
}

// ---------------------------------------------------------------------------------------------
// Names

constexpr std::array<SpectralOperator, 2> all_operators = {SpectralOperator::LBO, SpectralOperator::KLBO};
constexpr std::array<SpectralSignature, 4> all_signatures = {SpectralSignature::HKS, SpectralSignature::SIHKS,
                                                             SpectralSignature::WKS, SpectralSignature::IWKS};
constexpr std::array<SpectralEncoding, 3> all_encodings = {SpectralEncoding::FisherVector,
                                                           SpectralEncoding::SuperVector, SpectralEncoding::Moments};

std::string operator_name(SpectralOperator op) { return op == SpectralOperator::LBO ? "lbo" : "klbo"; }

std::string signature_name(SpectralSignature s) {
  switch (s) {
    case SpectralSignature::HKS: return "hks";
    case SpectralSignature::SIHKS: return "sihks";
    case SpectralSignature::WKS: return "wks";
    case SpectralSignature::IWKS: return "iwks";
  }
  return "";
}

std::string encoding_name(SpectralEncoding e) {
  switch (e) {
    case SpectralEncoding::FisherVector: return "fv";
    case SpectralEncoding::SuperVector: return "sv";
    case SpectralEncoding::Moments: return "moments";
  }
  return "";
}

std::string descriptor_name(SpectralOperator op, SpectralSignature s, SpectralEncoding e) {
  return operator_name(op) + "-" + signature_name(s) + "-" + encoding_name(e);
}

// ---------------------------------------------------------------------------------------------
// Per-frame and run-level computations

std::string eigenbasis_key(SpectralOperator op, int eigenpairs, double epsilon) {
  return "eigenbasis:" + operator_name(op) + ":" + std::to_string(eigenpairs) +
         (op == SpectralOperator::KLBO ? ":" + key_number(epsilon) : "");
}

std::string signature_key(SpectralOperator op, SpectralSignature s, const SpectralSettings& p, const SpectralRange& range) {
  std::string key = "signature:" + eigenbasis_key(op, p.eigenpairs, p.kinetic_epsilon) + ":" + signature_name(s) + ":" +
                    std::to_string(p.samples) + ":" + key_number(range.first_nonzero) + ":" + key_number(range.largest);
  if (s == SpectralSignature::SIHKS) key += ":" + std::to_string(p.frequencies);
  if (s == SpectralSignature::WKS) key += ":" + key_number(p.wks_variance);
  if (s == SpectralSignature::IWKS) key += ":" + key_number(p.iwks_variance) + ":" + key_number(p.beta);
  return key;
}

/// The spectral range the frame's signatures are sampled over (run grid or own spectrum).
SpectralRange sampling_range(const FrameContext& frame, SpectralOperator op, const SpectralSettings& p) {
  if (!p.run_grid) return spectral_range(frame_eigenbasis(frame, op, p.eigenpairs, p.kinetic_epsilon));
  return spectral_range(frame_eigenbasis(frame.run().first_frame(), op, p.eigenpairs, p.kinetic_epsilon));
}

/// Per-vertex weights of the encodings: Voronoi areas or 1, 0 on vertices outside the operator.
Eigen::VectorXd vertex_weights(const FrameContext& frame, const SpectralSettings& p) {
  const CotanLaplacian& op = frame_laplacian(frame);
  return p.area_weighted ? op.mass : Eigen::VectorXd(op.active.cast<double>());
}

GmmOptions dictionary_options(const SpectralSettings& p) {
  GmmOptions options;
  options.components = p.components;
  options.max_iterations = p.em_iterations;
  // A fixed number of iterations: a stopping threshold would make the dictionary jump with the
  // iteration at which the gain crosses it; without one the dictionary, and so every encoding,
  // depends continuously on the signatures (invariances hold to solver precision).
  options.tolerance = -std::numeric_limits<double>::infinity();
  options.seed = static_cast<std::uint64_t>(p.dictionary_seed);
  return options;
}

/// Up to \p count rows of positive weight, drawn without replacement with a seeded generator,
/// in the lexicographic order of their signatures: the dictionary then does not depend on the
/// order of the vertices (k-means++ and EM see the same sequence whatever the labelling).
std::vector<Eigen::Index> sample_rows(const Eigen::MatrixXd& X, const Eigen::VectorXd& weights, int count,
                                      std::uint64_t seed) {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < weights.size(); ++i)
    if (weights[i] > 0.0) rows.push_back(i);
  const auto signature_order = [&](Eigen::Index a, Eigen::Index b) {
    for (Eigen::Index j = 0; j < X.cols(); ++j)
      if (X(a, j) != X(b, j)) return X(a, j) < X(b, j);
    return weights[a] < weights[b];
  };
  std::sort(rows.begin(), rows.end(), signature_order);
  if (static_cast<int>(rows.size()) <= count) return rows;
  Rng rng(derive_seed(seed, 0, hash_name("spectral-dictionary-sample")));
  for (int i = 0; i < count; ++i) {
    const auto remaining = static_cast<std::uint64_t>(rows.size()) - static_cast<std::uint64_t>(i);
    const auto j = static_cast<std::size_t>(i) + static_cast<std::size_t>(rng.next() % remaining);
    std::swap(rows[static_cast<std::size_t>(i)], rows[j]);
  }
  rows.resize(static_cast<std::size_t>(count));
  std::sort(rows.begin(), rows.end(), signature_order);
  return rows;
}

/// Fits the dictionary on sampled rows of several signature matrices.
GaussianMixture fit_dictionary(const std::vector<std::pair<const Eigen::MatrixXd*, Eigen::VectorXd>>& sets,
                               const SpectralSettings& p) {
  const int per_set = (p.dictionary_samples + static_cast<int>(sets.size()) - 1) / static_cast<int>(sets.size());
  std::vector<std::vector<Eigen::Index>> chosen;
  Eigen::Index total = 0;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    chosen.push_back(sample_rows(*sets[s].first, sets[s].second, per_set,
                                 derive_seed(static_cast<std::uint64_t>(p.dictionary_seed), s, 0)));
    total += static_cast<Eigen::Index>(chosen.back().size());
  }
  if (total == 0) throw NumericalError("spectral dictionary: no vertex to fit it on");
  const Eigen::Index d = sets.front().first->cols();
  Eigen::MatrixXd X(total, d);
  Eigen::VectorXd w(total);
  Eigen::Index row = 0;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    // Each set keeps its weight proportions; sets weigh the same in total.
    const double set_total = [&] {
      double sum = 0.0;
      for (Eigen::Index i : chosen[s]) sum += sets[s].second[i];
      return sum;
    }();
    for (Eigen::Index i : chosen[s]) {
      X.row(row) = sets[s].first->row(i);
      w[row++] = sets[s].second[i] / set_total;
    }
  }
  return fit_gaussian_mixture(X, w, dictionary_options(p)).mixture;
}

/// The run's dictionary: fitted on the first frame's signatures (see the header).
const GaussianMixture& run_dictionary(const FrameContext& frame, SpectralOperator op, SpectralSignature s,
                                      const SpectralSettings& p) {
  const FrameContext& first = frame.run().first_frame();
  const SpectralRange range = spectral_range(frame_eigenbasis(first, op, p.eigenpairs, p.kinetic_epsilon));
  const std::string key = "dictionary:" + signature_key(op, s, p, range) + ":" + std::to_string(p.area_weighted) + ":" +
                          std::to_string(p.components) + ":" + std::to_string(p.em_iterations) + ":" +
                          std::to_string(p.dictionary_samples) + ":" + std::to_string(p.dictionary_seed);
  return frame.run().product<GaussianMixture>(key, [&] {
    const Eigen::MatrixXd& X = frame_signature(first, op, s, p, range);
    return fit_dictionary({{&X, vertex_weights(first, p)}}, p);
  });
}

// ---------------------------------------------------------------------------------------------
// The descriptors

/// What learn_spectral_dictionary needs to know about a descriptor of the family.
class SpectralDescriptorInfo {
 public:
  virtual ~SpectralDescriptorInfo() = default;
  virtual SpectralOperator spectral_operator() const = 0;
  virtual SpectralSignature spectral_signature() const = 0;
  virtual SpectralEncoding spectral_encoding() const = 0;
  virtual const SpectralSettings& settings() const = 0;
};

}  // namespace

/// One parameters type per combination, so that each exposes only its own fields.
template <SpectralOperator O, SpectralSignature S, SpectralEncoding E>
struct SpectralParameters : SpectralSettings {};

template <SpectralOperator O, SpectralSignature S, SpectralEncoding E>
void describe(ParameterList& list, SpectralParameters<O, S, E>& p) {
  list.integer("eigenpairs", p.eigenpairs, Range::at_least(3),
               "k smallest eigenpairs (paper: 300; 100 by default from measured cost and accuracy, see docs)");
  if (O == SpectralOperator::KLBO)
    list.real("kinetic_epsilon", p.kinetic_epsilon, Range::positive(),
              "KLBO density K = max(epsilon, s H), s = sqrt(area / 4 pi) (paper eq. 22: 1e-8)");
  if (S == SpectralSignature::HKS || S == SpectralSignature::SIHKS)
    list.integer("samples", p.samples, Range::at_least(2),
                 "times, log-spaced over [4 ln10 / lambda_max, 4 ln10 / lambda_f] (paper: 100)");
  if (S == SpectralSignature::SIHKS)
    list.integer("frequencies", p.frequencies, Range::at_least(1),
                 "Fourier magnitudes kept, at most samples - 1 (paper settings: the first 15)");
  if (S == SpectralSignature::WKS) {
    list.integer("samples", p.samples, Range::at_least(2), "energies over [log lambda_f, log lambda_max] (paper: 100)");
    list.real("wks_variance", p.wks_variance, Range::positive(),
              "Gaussian width in energy steps (Aubry et al.; paper: wksvar = 6)");
  }
  if (S == SpectralSignature::IWKS) {
    list.integer("samples", p.samples, Range::at_least(2),
                 "energies over [cbrt lambda_f, cbrt lambda_max] (paper eq. 26: 100)");
    list.real("iwks_variance", p.iwks_variance, Range::positive(),
              "Gaussian width in cube-root energy steps (paper: iwksvar 2.5 to 5 by benchmark; 5)");
    list.real("beta", p.beta, Range::at_least(0),
              "curvature term S = beta c / mean(c), c = max principal curvature (paper eq. 27: 0.5)");
  }
  list.boolean("run_grid", p.run_grid,
               "true: times/energies from the run's first frame's spectrum; false: each frame's own (the paper's "
               "per-shape grid)");
  if (E != SpectralEncoding::Moments) {
    list.boolean("area_weighted", p.area_weighted,
                 "true: vertices weigh their Voronoi area in dictionary and encoding; false: equal weights (paper's 1/T)");
    list.integer("components", p.components, Range::at_least(1), "GMM components K of the dictionary (paper settings: 38)");
    list.integer("em_iterations", p.em_iterations, Range::at_least(0),
                 "EM iterations, a fixed count (keeps the dictionary continuous in the data)");
    list.integer("dictionary_samples", p.dictionary_samples, Range::at_least(1),
                 "per-vertex signatures (seeded sample) of the run's first frame, or spread over the --dictionary "
                 "meshes, that the dictionary is fitted on; at least components");
    list.integer("dictionary_seed", p.dictionary_seed, Range::at_least(0),
                 "seed of the dictionary sample and k-means++ initialisation");
  }
  if (E == SpectralEncoding::FisherVector)
    list.boolean("improved", p.improved,
                 "true: power and L2 normalisation (Perronnin et al. 2010); false: raw eqs. 31-33 (default: a "
                 "first-frame dictionary gives that frame FV ~0, which L2 normalisation turns into noise)");
  if (E == SpectralEncoding::SuperVector) {
    list.real("sv_mass_weight", p.sv_mass_weight, Range::at_least(0),
              "s of eq. 34 in units of the dictionary's mean standard deviation (1)");
    list.boolean("sv_normalize", p.sv_normalize, "L2-normalise the super vector");
  }
}

template <SpectralOperator O, SpectralSignature S, SpectralEncoding E>
void validate(const SpectralParameters<O, S, E>& p) {
  if (S == SpectralSignature::SIHKS && p.frequencies > p.samples - 1)
    throw OptionError("frequencies must be at most samples - 1");
  if (E != SpectralEncoding::Moments && p.dictionary_samples < p.components)
    throw OptionError("dictionary_samples must be at least components");
}

namespace {

template <SpectralOperator O, SpectralSignature S, SpectralEncoding E>
class SpectralDescriptor final : public DescriptorWithParameters<SpectralParameters<O, S, E>>,
                                 public SpectralDictionaryUser,
                                 public SpectralDescriptorInfo {
  using Base = DescriptorWithParameters<SpectralParameters<O, S, E>>;

 public:
  SpectralDescriptor() : Base(SpectralParameters<O, S, E>{}, Metric::L2), name_(descriptor_name(O, S, E)) {}

  std::string_view name() const override { return name_; }
  std::string_view summary() const override { return summary_text(); }
  std::string_view citation() const override { return citation_text(); }
  Metric default_metric() const override { return Metric::L2; }
  /// Intrinsic operators; the signatures are made dimensionless (scaled by the total mass, the
  /// KLBO density by sqrt(area)), the grid and dictionary come from the run's own first frame.
  Invariance invariance() const override { return Invariance::similarity(); }

  Eigen::VectorXd compute(const FrameContext& frame) const override {
    const SpectralSettings& p = this->params_;
    const SpectralRange range = sampling_range(frame, O, p);
    const Eigen::MatrixXd& X = frame_signature(frame, O, S, p, range);
    const Eigen::VectorXd w = vertex_weights(frame, p);
    if (E == SpectralEncoding::Moments) {
      // Area-weighted mean and standard deviation of each signature dimension over the surface.
      const Eigen::VectorXd p_w = w / w.sum();
      const Eigen::VectorXd mean = X.transpose() * p_w;
      const Eigen::VectorXd second = X.cwiseAbs2().transpose() * p_w;
      Eigen::VectorXd out(2 * X.cols());
      out << mean, (second - mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
      return out;
    }
    const GaussianMixture& gmm = dictionary_ ? *dictionary_ : run_dictionary(frame, O, S, p);
    if (gmm.dimensions() != X.cols())
      throw NumericalError(name_ + ": the dictionary has " + std::to_string(gmm.dimensions()) +
                           " dimensions, the signature " + std::to_string(X.cols()));
    // The posteriors are the encodings' cost: the Fisher and the super vector of one signature
    // over one dictionary share them (the dictionary object, run-level or --dictionary, lives
    // through the run, so its address identifies it).
    const std::string key = "posterior-moments:" + signature_key(O, S, p, range) + ":" +
                            std::to_string(p.area_weighted) + ":" +
                            std::to_string(reinterpret_cast<std::uintptr_t>(&gmm));
    const PosteriorMoments& moments =
        frame.product<PosteriorMoments>(key, [&] { return posterior_moments(gmm, X, w); });
    if (E == SpectralEncoding::FisherVector) return fisher_vector(gmm, moments, p.improved != 0);
    const double s = p.sv_mass_weight * gmm.variances.cwiseSqrt().mean();
    return super_vector(gmm, moments, s, p.sv_normalize != 0);
  }

  /// The run's dictionary (and so the first frame's eigenbasis and signature).
  void prepare_run(const FrameContext& first) const override {
    if (E != SpectralEncoding::Moments && !dictionary_) run_dictionary(first, O, S, this->params_);
  }

  void set_dictionary(std::shared_ptr<const GaussianMixture> dictionary) override { dictionary_ = std::move(dictionary); }
  std::string vector_key() const override { return dictionary_ ? std::string() : Descriptor::vector_key(); }
  std::shared_ptr<const GaussianMixture> dictionary() const override { return dictionary_; }

  SpectralOperator spectral_operator() const override { return O; }
  SpectralSignature spectral_signature() const override { return S; }
  SpectralEncoding spectral_encoding() const override { return E; }
  const SpectralSettings& settings() const override { return this->params_; }

 private:
  static std::string_view summary_text() {
    static const std::string text = [] {
      const std::string signature = S == SpectralSignature::HKS     ? "heat kernel signature"
                                    : S == SpectralSignature::SIHKS ? "scale-invariant heat kernel signature"
                                    : S == SpectralSignature::WKS   ? "wave kernel signature"
                                                                    : "improved wave kernel signature with curvature term";
      const std::string op = O == SpectralOperator::LBO ? "Laplace-Beltrami operator"
                                                        : "kinetic (mean-curvature weighted) Laplace-Beltrami operator";
      const std::string encoding = E == SpectralEncoding::FisherVector ? "Fisher vector over a GMM dictionary"
                                   : E == SpectralEncoding::SuperVector ? "super vector over a GMM dictionary"
                                                                        : "area-weighted mean and standard deviation over the surface";
      return signature + " on the " + op + ", per frame as its " + encoding +
             (E == SpectralEncoding::Moments ? "" : " learned from the run's first frame (or the --dictionary meshes)");
    }();
    return text;
  }
  static std::string_view citation_text() {
    static const std::string text = [] {
      std::string cite = "Curvature-based spectral signatures for non-rigid shape retrieval (KLBO-IWKS paper), sections 3-5";
      if (S == SpectralSignature::HKS) cite += "; Sun, Ovsjanikov, Guibas, SGP 2009";
      if (S == SpectralSignature::SIHKS) cite += "; Bronstein, Kokkinos, CVPR 2010";
      if (S == SpectralSignature::WKS) cite += "; Aubry, Schlickewei, Cremers, ICCV 2011";
      if (S == SpectralSignature::IWKS) cite += "; Limberger, Wilson 2015";
      if (E == SpectralEncoding::FisherVector) cite += "; Perronnin, Sanchez, Mensink, ECCV 2010";
      if (E == SpectralEncoding::SuperVector) cite += "; Zhou, Yu, Zhang, Huang, ECCV 2010";
      return cite;
    }();
    return text;
  }

  std::string name_;
  std::shared_ptr<const GaussianMixture> dictionary_;
};

template <SpectralOperator O, SpectralSignature S, SpectralEncoding E>
std::unique_ptr<Descriptor> make_one() {
  return std::make_unique<SpectralDescriptor<O, S, E>>();
}

using Factory = std::unique_ptr<Descriptor> (*)();

template <SpectralOperator O, SpectralSignature S>
void add_encodings(std::vector<std::pair<std::string, Factory>>& out) {
  out.emplace_back(descriptor_name(O, S, SpectralEncoding::FisherVector), &make_one<O, S, SpectralEncoding::FisherVector>);
  out.emplace_back(descriptor_name(O, S, SpectralEncoding::SuperVector), &make_one<O, S, SpectralEncoding::SuperVector>);
  out.emplace_back(descriptor_name(O, S, SpectralEncoding::Moments), &make_one<O, S, SpectralEncoding::Moments>);
}

template <SpectralOperator O>
void add_signatures(std::vector<std::pair<std::string, Factory>>& out) {
  add_encodings<O, SpectralSignature::HKS>(out);
  add_encodings<O, SpectralSignature::SIHKS>(out);
  add_encodings<O, SpectralSignature::WKS>(out);
  add_encodings<O, SpectralSignature::IWKS>(out);
}

const std::vector<std::pair<std::string, Factory>>& factories() {
  static const std::vector<std::pair<std::string, Factory>> list = [] {
    std::vector<std::pair<std::string, Factory>> out;
    add_signatures<SpectralOperator::LBO>(out);
    add_signatures<SpectralOperator::KLBO>(out);
    return out;
  }();
  return list;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public functions

const CotanLaplacian& frame_laplacian(const FrameContext& frame) {
  return frame.product<CotanLaplacian>("", [&f = frame] { return cotan_laplacian(f.mesh()); });
}

const PrincipalCurvatures& frame_curvatures(const FrameContext& frame) {
  return frame.product<PrincipalCurvatures>("", [&f = frame] { return principal_curvatures(f.mesh()); });
}

const OperatorEigenbasis& frame_eigenbasis(const FrameContext& frame, SpectralOperator op, int eigenpairs,
                                           double kinetic_epsilon) {
  return frame.product<OperatorEigenbasis>(eigenbasis_key(op, eigenpairs, kinetic_epsilon), [&] {
    const CotanLaplacian& laplacian = frame_laplacian(frame);
    EigenSolveOptions options;
    options.eigenpairs = eigenpairs;
    // seqsim's Lanczos: the same eigenpairs as Spectra's to its tolerance, at about half the cost
    // (docs/descriptors-spectral.md, "Measured"). The signatures square the eigenvectors, so the
    // signs the solver picks do not matter.
    options.method = EigenMethod::Lanczos;
    if (op == SpectralOperator::LBO) return operator_eigenbasis(laplacian, Eigen::VectorXd(), options);
    const Eigen::VectorXd density =
        kinetic_density(frame_curvatures(frame).mean, laplacian.mass.sum(), kinetic_epsilon);
    return operator_eigenbasis(laplacian, density, options);
  });
}

const Eigen::MatrixXd& frame_signature(const FrameContext& frame, SpectralOperator op, SpectralSignature signature,
                                       const SpectralSettings& p, const SpectralRange& range) {
  return frame.product<Eigen::MatrixXd>(signature_key(op, signature, p, range), [&]() -> Eigen::MatrixXd {
    const OperatorEigenbasis& basis = frame_eigenbasis(frame, op, p.eigenpairs, p.kinetic_epsilon);
    // Scaling by the total mass makes HKS and WKS values dimensionless (their eigenvectors are
    // normalised so that sum_i B_i phi_i^2 = 1): a uniform scaling of the run leaves them as they are.
    const double mass = basis.B.sum();
    switch (signature) {
      case SpectralSignature::HKS: return mass * heat_kernel_signature(basis, heat_kernel_times(range, p.samples));
      case SpectralSignature::SIHKS:
        // From the frame's HKS at the same times (shared with the HKS descriptors; its mass
        // factor cancels in the differences of logs).
        return scale_invariant_heat_kernel_signature(frame_signature(frame, op, SpectralSignature::HKS, p, range),
                                                     p.frequencies);
      case SpectralSignature::WKS: {
        const Eigen::VectorXd e = wave_kernel_log_energies(range, p.samples);
        return mass * wave_kernel_signature(basis, e, p.wks_variance * (e[1] - e[0]));
      }
      case SpectralSignature::IWKS: {
        const Eigen::VectorXd e = improved_wave_kernel_energies(range, p.samples);
        const CotanLaplacian& laplacian = frame_laplacian(frame);
        const Eigen::VectorXd term = iwks_curvature_term(frame_curvatures(frame).k1, laplacian.mass, p.beta);
        Eigen::MatrixXd out = mass * improved_wave_kernel_signature(basis, e, p.iwks_variance * (e[1] - e[0]),
                                                                    Eigen::VectorXd::Zero(term.size()));
        out.colwise() += term;
        return out;
      }
    }
    throw NumericalError("spectral signature: unknown kind");
  });
}

bool uses_spectral_dictionary(const Descriptor& descriptor) {
  const auto* info = dynamic_cast<const SpectralDescriptorInfo*>(&descriptor);
  return info && info->spectral_encoding() != SpectralEncoding::Moments;
}

std::shared_ptr<const GaussianMixture> learn_spectral_dictionary(const Descriptor& descriptor,
                                                                 const std::vector<TriangleSoup>& meshes) {
  return learn_spectral_dictionaries({&descriptor}, meshes).front();
}

std::vector<std::shared_ptr<const GaussianMixture>> learn_spectral_dictionaries(
    const std::vector<const Descriptor*>& descriptors, const std::vector<TriangleSoup>& meshes) {
  std::vector<const SpectralDescriptorInfo*> infos;
  for (const Descriptor* descriptor : descriptors) {
    if (!uses_spectral_dictionary(*descriptor))
      throw OptionError(std::string(descriptor->name()) + " does not use a dictionary");
    infos.push_back(dynamic_cast<const SpectralDescriptorInfo*>(descriptor));
  }
  if (meshes.empty()) throw OptionError("a dictionary needs at least one mesh");
  const auto run = RunContext::from_first_frame(meshes.front());
  // One context per mesh for all descriptors: Laplacian, curvature, eigenbasis per operator and
  // k, and each signature are computed once and shared (FrameContext::product is thread-safe).
  std::vector<std::unique_ptr<FrameContext>> contexts;
  for (std::size_t i = 0; i < meshes.size(); ++i)
    contexts.push_back(std::make_unique<FrameContext>(meshes[i], i, 0, run));
  std::vector<std::shared_ptr<const GaussianMixture>> out;
  for (const SpectralDescriptorInfo* info : infos) {
    const SpectralSettings& p = info->settings();
    const SpectralOperator op = info->spectral_operator();
    const SpectralSignature s = info->spectral_signature();
    std::vector<std::pair<const Eigen::MatrixXd*, Eigen::VectorXd>> sets(contexts.size());
    // The first mesh's grid first (the others may sample on it), then the rest in parallel.
    const auto signature_of = [&](std::size_t i) {
      const SpectralRange range = sampling_range(*contexts[i], op, p);
      sets[i] = {&frame_signature(*contexts[i], op, s, p, range), vertex_weights(*contexts[i], p)};
    };
    signature_of(0);
    tbb::parallel_for(std::size_t{1}, contexts.size(), signature_of);
    out.push_back(std::make_shared<const GaussianMixture>(fit_dictionary(sets, p)));
  }
  return out;
}

std::vector<std::string> spectral_descriptor_names() {
  std::vector<std::string> names;
  for (const auto& entry : factories()) names.push_back(entry.first);
  return names;
}

std::unique_ptr<Descriptor> make_spectral_descriptor(const std::string& name) {
  for (const auto& [entry_name, factory] : factories())
    if (entry_name == name) return factory();
  throw OptionError("unknown spectral descriptor '" + name + "'");
}

namespace {

/// The spectral family: 24 descriptors, and --dictionary FILES, which fits the GMM dictionary of
/// every selected FV / SV descriptor on the given meshes (files or directories, comma-separated,
/// repeatable) instead of on the run's first frame, before the run starts.
class SpectralFamily : public DescriptorFamily {
 public:
  std::string_view name() const override { return "spectral"; }
  std::vector<std::string> descriptor_names() const override { return spectral_descriptor_names(); }
  std::unique_ptr<Descriptor> make(const std::string& name) const override { return make_spectral_descriptor(name); }
  std::vector<FamilyOption> options() const override {
    return {{"dictionary", "FILES",
             "comma-separated mesh files or directories (repeatable): fit the GMM dictionary of every spectral "
             "-fv and -sv descriptor on them instead of on the run's first frame"}};
  }
  bool configure(const FamilyOption&, const std::vector<std::string>& values,
                 const std::vector<std::shared_ptr<Descriptor>>& selected, const FamilySetup& setup) const override {
    const std::vector<std::string> arguments = option_list_items("dictionary", values);
    std::vector<const Descriptor*> users;
    std::vector<SpectralDictionaryUser*> targets;
    for (const auto& d : selected)
      if (uses_spectral_dictionary(*d))
        users.push_back(d.get()), targets.push_back(dynamic_cast<SpectralDictionaryUser*>(d.get()));
    if (users.empty()) return false;  // the meshes are not even read
    std::vector<TriangleSoup> meshes;
    try {
      for (const std::string& path : collect_frame_paths(arguments, false)) meshes.push_back(read_mesh(path).mesh);
    } catch (const Error& error) {
      throw InputError("--dictionary", 0, error.what());
    }
    tbb::global_control parallelism(
        tbb::global_control::max_allowed_parallelism,
        static_cast<std::size_t>(setup.threads > 0 ? setup.threads : tbb::info::default_concurrency()));
    std::vector<std::shared_ptr<const GaussianMixture>> dictionaries;
    try {
      dictionaries = learn_spectral_dictionaries(users, meshes);
    } catch (const NumericalError& error) {
      throw NumericalError(std::string("--dictionary: ") + error.what());
    }
    for (std::size_t i = 0; i < targets.size(); ++i) targets[i]->set_dictionary(dictionaries[i]);
    return true;
  }
};

}  // namespace

const DescriptorFamily& spectral_family() {
  static const SpectralFamily family;
  return family;
}

}  // namespace seqsim
