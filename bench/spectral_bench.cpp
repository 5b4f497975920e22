// Spectral family cost per frame: operator assembly, curvature, the eigen solve (k = 50, 100,
// 300; Eigen vs CHOLMOD factorisation), the four signatures, the dictionary fit and the two
// encodings. The mesh is $SEQSIM_SPECTRAL_MESH (e.g. a frame of ../shared/data's crane or
// elephant-gallop), else a 10,242-vertex icosphere so that the benchmark always runs.
//
//   SEQSIM_SPECTRAL_MESH=/tmp/data/crane/mesh_0000.obj build/bench/seqsim_bench --benchmark_filter=spectral

#include <benchmark/benchmark.h>

#include <Eigen/SparseCholesky>

#include <cstdlib>
#include <memory>
#include <string>

#include "seqsim/descriptors/gaussian_mixture.hpp"
#include "seqsim/descriptors/spectral_descriptors.hpp"
#include "seqsim/descriptors/spectral_signatures.hpp"
#include "seqsim/geometry/curvature.hpp"
#include "seqsim/geometry/eigen_solver.hpp"
#include "seqsim/geometry/lanczos.hpp"
#include "seqsim/geometry/laplacian.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/mesh_reader.hpp"

namespace {

using namespace seqsim;

const TriangleSoup& bench_mesh() {
  static const TriangleSoup mesh = [] {
    const char* path = std::getenv("SEQSIM_SPECTRAL_MESH");
    return path ? read_mesh(path).mesh : icosphere(5, 1.0);
  }();
  return mesh;
}

void label(benchmark::State& state) {
  state.counters["vertices"] = static_cast<double>(bench_mesh().V.rows());
}

void spectral_laplacian_assembly(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(cotan_laplacian(bench_mesh()).W.nonZeros());
  label(state);
}
BENCHMARK(spectral_laplacian_assembly)->Unit(benchmark::kMillisecond);

void spectral_curvature(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(principal_curvatures(bench_mesh()).mean.data());
  label(state);
}
BENCHMARK(spectral_curvature)->Unit(benchmark::kMillisecond);

/// Args: k, factorisation (0 Eigen, 1 CHOLMOD), operator (0 LBO, 1 KLBO), Lanczos (0 Spectra's,
/// 1 seqsim's).
void spectral_eigen_solve(benchmark::State& state) {
  const auto factorization = state.range(1) ? Factorization::Cholmod : Factorization::Eigen;
  if (factorization == Factorization::Cholmod && !have_cholmod()) {
    state.SkipWithError("built without CHOLMOD");
    return;
  }
  const CotanLaplacian op = cotan_laplacian(bench_mesh());
  Eigen::VectorXd density;
  if (state.range(2)) density = kinetic_density(principal_curvatures(bench_mesh()).mean, op.mass.sum());
  EigenSolveOptions options;
  options.eigenpairs = static_cast<int>(state.range(0));
  options.method = state.range(3) ? EigenMethod::Lanczos : EigenMethod::Sparse;
  options.factorization = factorization;
  EigenSolveReport report;
  for (auto _ : state) report = operator_eigenbasis(op, density, options).report;
  label(state);
  state.counters["factor_s"] = report.factor_seconds;
  state.counters["restarts"] = report.iterations;
  state.counters["solves"] = report.operations;
  state.counters["reorthogonalised"] = report.reorthogonalizations;
  state.SetLabel(report.method);
}
BENCHMARK(spectral_eigen_solve)
    ->ArgsProduct({{50, 100, 300}, {0, 1}, {0}, {0, 1}})
    ->Args({100, 1, 1, 0})
    ->Args({100, 0, 1, 0})
    ->Args({100, 0, 1, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

/// seqsim's Lanczos alone on the LBO's shift-invert operator (k = 100, Eigen's LDL^T solves),
/// reorthogonalising against every earlier vector (arg 0) or selectively (arg 1, the default).
void spectral_lanczos_reorthogonalization(benchmark::State& state) {
  const CotanLaplacian op = cotan_laplacian(bench_mesh());
  const Eigen::Index n = op.W.rows();
  Eigen::SparseMatrix<double> mass(n, n);
  mass.setIdentity();
  mass.diagonal() = op.mass;
  const Eigen::SparseMatrix<double> shifted = op.W + (1e-2 / op.mass.sum()) * mass;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor(shifted);
  Eigen::VectorXd scaled(n);
  const LinearOperator apply = [&](const double* x, double* y) {
    scaled = op.mass.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x, n));
    Eigen::Map<Eigen::VectorXd>(y, n) = factor.solve(scaled);
  };
  LanczosOptions options;
  options.wanted = 100;
  options.selective = state.range(0) != 0;
  LanczosResult result;
  for (auto _ : state) result = lanczos_largest(apply, op.mass, options);
  label(state);
  state.counters["steps"] = result.steps;
  state.counters["reorthogonalised"] = result.reorthogonalizations;
  state.counters["columns"] = static_cast<double>(result.reorthogonalized_columns);
}
BENCHMARK(spectral_lanczos_reorthogonalization)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// One frame's LBO eigenbasis with k = 100, for the signature and encoding benchmarks.
const OperatorEigenbasis& bench_basis() {
  static const OperatorEigenbasis basis = [] {
    EigenSolveOptions options;
    options.eigenpairs = 100;
    return operator_eigenbasis(cotan_laplacian(bench_mesh()), Eigen::VectorXd(), options);
  }();
  return basis;
}

/// Arg: 0 HKS, 1 SIHKS, 2 WKS, 3 IWKS (100 samples; 15 frequencies).
void spectral_signature(benchmark::State& state) {
  const OperatorEigenbasis& basis = bench_basis();
  const SpectralRange range = spectral_range(basis);
  const Eigen::VectorXd times = heat_kernel_times(range, 100);
  const Eigen::VectorXd log_e = wave_kernel_log_energies(range, 100), cbrt_e = improved_wave_kernel_energies(range, 100);
  const Eigen::VectorXd term = iwks_curvature_term(principal_curvatures(bench_mesh()).k1, basis.B, 0.5);
  for (auto _ : state) {
    switch (state.range(0)) {
      case 0: benchmark::DoNotOptimize(heat_kernel_signature(basis, times).data()); break;
      case 1: benchmark::DoNotOptimize(scale_invariant_heat_kernel_signature(basis, times, 15).data()); break;
      case 2: benchmark::DoNotOptimize(wave_kernel_signature(basis, log_e, 6.0 * (log_e[1] - log_e[0])).data()); break;
      default:
        benchmark::DoNotOptimize(improved_wave_kernel_signature(basis, cbrt_e, 5.0 * (cbrt_e[1] - cbrt_e[0]), term).data());
    }
  }
  label(state);
}
BENCHMARK(spectral_signature)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

/// The mesh's WKS (100 energies) scaled as the descriptors use it.
const Eigen::MatrixXd& bench_wks() {
  static const Eigen::MatrixXd X = [] {
    const OperatorEigenbasis& basis = bench_basis();
    const Eigen::VectorXd e = wave_kernel_log_energies(spectral_range(basis), 100);
    return Eigen::MatrixXd(basis.B.sum() * wave_kernel_signature(basis, e, 6.0 * (e[1] - e[0])));
  }();
  return X;
}

/// Dictionary: the paper's K = 38 on up to 10,000 signatures of 100 dimensions, 100 EM iterations.
void spectral_dictionary_em(benchmark::State& state) {
  const Eigen::MatrixXd& X = bench_wks();
  const Eigen::MatrixXd sample = X.topRows(std::min<Eigen::Index>(X.rows(), 10000));
  GmmOptions options;
  options.components = 38;
  options.max_iterations = 100;
  options.tolerance = -1.0;
  for (auto _ : state) benchmark::DoNotOptimize(fit_gaussian_mixture(sample, bench_basis().B.head(sample.rows()), options));
  state.counters["samples"] = static_cast<double>(sample.rows());
}
BENCHMARK(spectral_dictionary_em)->Iterations(1)->Unit(benchmark::kMillisecond);

/// Arg: 0 Fisher vector, 1 super vector, of one frame (all vertices, K = 38, D = 100).
void spectral_encoding(benchmark::State& state) {
  const Eigen::MatrixXd& X = bench_wks();
  static const GaussianMixture gmm = [&] {
    GmmOptions options;
    options.components = 38;
    options.max_iterations = 20;
    return fit_gaussian_mixture(X, Eigen::VectorXd(), options).mixture;
  }();
  for (auto _ : state) {
    if (state.range(0) == 0) benchmark::DoNotOptimize(fisher_vector(gmm, X, bench_basis().B, false).data());
    else benchmark::DoNotOptimize(super_vector(gmm, X, bench_basis().B, 1.0, true).data());
  }
  label(state);
}
BENCHMARK(spectral_encoding)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

}  // namespace
