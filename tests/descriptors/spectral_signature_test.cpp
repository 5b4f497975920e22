// Per-vertex spectral signatures: closed forms (HKS limit, heat trace, WKS normalisation), SIHKS
// scale invariance, invariance of every signature under rigid motion and vertex relabelling, on
// the LBO and the KLBO.

#include <catch2/catch.hpp>
#include <cmath>

#include "descriptor_checks.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/spectral_descriptors.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/descriptors/spectral_signatures.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

/// A bumpy ellipsoid: no symmetry, so no eigenvalue multiplicity cut by the truncation at k.
TriangleSoup bumpy_ellipsoid(int subdivisions = 3) {
  TriangleSoup mesh = icosphere(subdivisions, 1.0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const Eigen::Vector3d p = mesh.V.row(v).transpose();
    const double bump = 1.0 + 0.15 * std::sin(3.0 * p.x() + 1.0) * std::cos(2.0 * p.y()) + 0.1 * p.z() * p.z();
    mesh.V.row(v) = (bump * Eigen::Vector3d(p.x(), 0.8 * p.y(), 0.6 * p.z())).transpose();
  }
  return mesh;
}

OperatorEigenbasis basis_of(const TriangleSoup& mesh, SpectralOperator op, int k = 40) {
  const FrameContext frame(mesh, 0, 1, RunContext::from_first_frame(mesh));
  return frame_eigenbasis(frame, op, k);
}

/// All four signatures of one eigenbasis, on grids from \p range.
std::vector<Eigen::MatrixXd> all_signatures(const TriangleSoup& mesh, const OperatorEigenbasis& basis,
                                            const SpectralRange& range) {
  const Eigen::VectorXd times = heat_kernel_times(range, 50);
  const Eigen::VectorXd log_e = wave_kernel_log_energies(range, 50);
  const Eigen::VectorXd cbrt_e = improved_wave_kernel_energies(range, 50);
  const FrameContext frame(mesh, 0, 1, RunContext::from_first_frame(mesh));
  const Eigen::VectorXd term = iwks_curvature_term(frame_curvatures(frame).k1, frame_laplacian(frame).mass, 0.5);
  return {heat_kernel_signature(basis, times), scale_invariant_heat_kernel_signature(basis, times, 15),
          wave_kernel_signature(basis, log_e, 6.0 * (log_e[1] - log_e[0])),
          improved_wave_kernel_signature(basis, cbrt_e, 5.0 * (cbrt_e[1] - cbrt_e[0]), term)};
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, a.cwiseAbs().maxCoeff());
}

}  // namespace

TEST_CASE("HKS tends to 1/area as t grows, and its B-weighted sum is the heat trace") {
  const TriangleSoup mesh = bumpy_ellipsoid();
  const OperatorEigenbasis basis = basis_of(mesh, SpectralOperator::LBO);
  const double area = basis.B.sum();
  CHECK(area == Approx(face_areas(mesh).sum()));
  const SpectralRange range = spectral_range(basis);
  Eigen::VectorXd times(3);
  times << 0.1 / range.first_nonzero, 1.0 / range.first_nonzero, 40.0 / range.first_nonzero;
  const Eigen::MatrixXd h = heat_kernel_signature(basis, times);
  CHECK((h.col(2).array() * area - 1.0).abs().maxCoeff() < 1e-9);
  CHECK((h.col(0).array() * area - 1.0).abs().maxCoeff() > 0.01);  // not yet at the limit
  for (Eigen::Index j = 0; j < times.size(); ++j) {
    double trace = 0.0;
    for (Eigen::Index k = 0; k < basis.values.size(); ++k) trace += std::exp(-std::max(0.0, basis.values[k]) * times[j]);
    CHECK(basis.B.dot(h.col(j)) == Approx(trace).epsilon(1e-10));
  }
}

TEST_CASE("WKS and the IWKS wave part are normalised: sum_x B_x w(x, e) = 1 for every energy") {
  const TriangleSoup mesh = bumpy_ellipsoid();
  for (SpectralOperator op : {SpectralOperator::LBO, SpectralOperator::KLBO}) {
    const OperatorEigenbasis basis = basis_of(mesh, op);
    const SpectralRange range = spectral_range(basis);
    const Eigen::VectorXd log_e = wave_kernel_log_energies(range, 30);
    const Eigen::MatrixXd w = wave_kernel_signature(basis, log_e, 6.0 * (log_e[1] - log_e[0]));
    CHECK(((basis.B.transpose() * w).array() - 1.0).abs().maxCoeff() < 1e-9);
    const Eigen::VectorXd cbrt_e = improved_wave_kernel_energies(range, 30);
    const Eigen::MatrixXd iw = improved_wave_kernel_signature(basis, cbrt_e, 5.0 * (cbrt_e[1] - cbrt_e[0]),
                                                              Eigen::VectorXd::Zero(mesh.V.rows()));
    CHECK(((basis.B.transpose() * iw).array() - 1.0).abs().maxCoeff() < 1e-9);
    CHECK(log_e[0] == Approx(std::log(range.first_nonzero)));
    CHECK(cbrt_e[29] == Approx(std::cbrt(range.largest)));
  }
}

TEST_CASE("the IWKS curvature term has mean beta and adds to every energy") {
  Eigen::VectorXd c(4), w(4);
  c << 1.0, 2.0, 3.0, 100.0;
  w << 1.0, 1.0, 2.0, 0.0;
  const Eigen::VectorXd s = iwks_curvature_term(c, w, 0.5);
  CHECK(s[3] == 0.0);
  CHECK((w.dot(s) / w.sum()) == Approx(0.5));
  CHECK(s[1] == Approx(0.5 * 2.0 / 2.25));
  // Where mean(c) is not positive (an open surface wound so that c is mostly negative) the scale
  // is the mean of |c|: here 2.25 again, so the term is the negative of the one above.
  const Eigen::VectorXd negative = -c;
  CHECK(iwks_curvature_scale(negative, w) == Approx(2.25));
  CHECK(iwks_curvature_term(negative, w, 0.5).isApprox(-s));
  Eigen::VectorXd mixed(4);
  mixed << 1.0, -2.0, -1.0, 100.0;  // weighted mean -0.75, mean |c| 1.25
  CHECK(iwks_curvature_scale(mixed, w) == Approx(1.25));
  CHECK(iwks_curvature_scale(c, w) == Approx(2.25));  // the paper's mean(c) where it is positive
  // A flat surface: no curvature, no term, no error.
  CHECK(iwks_curvature_term(Eigen::VectorXd::Zero(4), w, 0.5).isZero());
  CHECK_THROWS_AS(iwks_curvature_scale(c, Eigen::VectorXd::Zero(4)), NumericalError);
}

TEST_CASE("IWKS describes open and inside-out surfaces and ignores the winding of a closed one") {
  const TriangleSoup closed = bumpy_ellipsoid();
  TriangleSoup inside_out = closed;
  inside_out.F.col(1).swap(inside_out.F.col(2));
  // An open surface: the ellipsoid without its top, and the same wound the other way round (its
  // maximum principal curvature is then mostly negative: the paper's mean(c) does not exist).
  TriangleSoup open;
  open.V = closed.V;
  std::vector<int> kept;
  for (Eigen::Index f = 0; f < closed.F.rows(); ++f)
    if (closed.V(closed.F(f, 0), 2) < 0.3) for (int k = 0; k < 3; ++k) kept.push_back(closed.F(f, k));
  open.F = Eigen::Map<const Faces>(kept.data(), static_cast<Eigen::Index>(kept.size() / 3), 3);
  REQUIRE(count_boundary_edges(open.F) > 0);
  TriangleSoup open_reversed = open;
  open_reversed.F.col(1).swap(open_reversed.F.col(2));
  {
    const FrameContext frame(open_reversed, 0, 1, RunContext::from_first_frame(open_reversed));
    const PrincipalCurvatures& c = frame_curvatures(frame);
    REQUIRE(c.k1.dot(frame_laplacian(frame).mass) < 0.0);
  }
  for (const std::string name : {"lbo-iwks-moments", "klbo-iwks-moments"}) {
    INFO(name);
    const auto descriptor = make_descriptor(name);
    const Eigen::VectorXd a = test::describe_frame(*descriptor, closed);
    const Eigen::VectorXd b = test::describe_frame(*descriptor, inside_out);
    CHECK(relative_difference(a, b) < 1e-9);
    for (const TriangleSoup* mesh : {&open, &open_reversed}) {
      Eigen::VectorXd v;
      CHECK_NOTHROW(v = test::describe_frame(*descriptor, *mesh));
      CHECK(v.size() == a.size());
      CHECK(v.allFinite());
    }
  }
}

TEST_CASE("SIHKS is unchanged by a uniform scaling of the mesh") {
  const TriangleSoup mesh = bumpy_ellipsoid();
  const TriangleSoup scaled = transformed(mesh, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 2.5);
  const OperatorEigenbasis a = basis_of(mesh, SpectralOperator::LBO), b = basis_of(scaled, SpectralOperator::LBO);
  CHECK(b.values[5] == Approx(a.values[5] / (2.5 * 2.5)).epsilon(1e-8));
  // Each mesh on its own spectrum's grid (the scaled grid is the original times 2.5^2): exact.
  const Eigen::MatrixXd sa = scale_invariant_heat_kernel_signature(a, heat_kernel_times(spectral_range(a), 100), 15);
  const Eigen::MatrixXd sb = scale_invariant_heat_kernel_signature(b, heat_kernel_times(spectral_range(b), 100), 15);
  CHECK(relative_difference(sa, sb) < 1e-6);
  // From the HKS matrix itself at any positive scale (the descriptors take the mass-scaled HKS):
  // the same up to rounding.
  const Eigen::MatrixXd heat = heat_kernel_signature(a, heat_kernel_times(spectral_range(a), 100));
  CHECK(relative_difference(scale_invariant_heat_kernel_signature(37.5 * heat, 15), sa) < 1e-12);
  CHECK_THROWS_AS(scale_invariant_heat_kernel_signature(heat, 100), NumericalError);
  // The plain HKS is not scale invariant: its values drop by 2.5^2.
  const Eigen::MatrixXd ha = heat_kernel_signature(a, heat_kernel_times(spectral_range(a), 20));
  const Eigen::MatrixXd hb = heat_kernel_signature(b, heat_kernel_times(spectral_range(b), 20));
  CHECK(relative_difference(ha, 6.25 * hb) < 1e-6);
  CHECK(relative_difference(ha, hb) > 0.5);
  // On one fixed grid, the Fourier modulus absorbs the shift of log t only approximately
  // (Bronstein and Kokkinos): a wide grid with decaying ends keeps it close.
  SpectralRange wide = spectral_range(a);
  wide.first_nonzero /= 1e3;
  wide.largest *= 1e3;
  const Eigen::VectorXd times = heat_kernel_times(wide, 200);
  const Eigen::MatrixXd fa = scale_invariant_heat_kernel_signature(a, times, 6);
  const Eigen::MatrixXd fb = scale_invariant_heat_kernel_signature(b, times, 6);
  CHECK(relative_difference(fa, fb) < 0.1);
}

TEST_CASE("every signature is unchanged by rigid motion and follows a vertex relabelling, LBO and KLBO") {
  const TriangleSoup mesh = bumpy_ellipsoid();
  const TriangleSoup moved = transformed(mesh, test::some_rotation(0.9), Eigen::Vector3d(-2, 5, 1));
  const TriangleSoup relabelled = test::relabelled(mesh);
  const Eigen::Index n = mesh.V.rows();
  for (SpectralOperator op : {SpectralOperator::LBO, SpectralOperator::KLBO}) {
    const OperatorEigenbasis basis = basis_of(mesh, op);
    const SpectralRange range = spectral_range(basis);
    const auto original = all_signatures(mesh, basis, range);
    const auto rigid = all_signatures(moved, basis_of(moved, op), range);
    const auto permuted = all_signatures(relabelled, basis_of(relabelled, op), range);
    for (std::size_t s = 0; s < original.size(); ++s) {
      INFO("operator " << (op == SpectralOperator::LBO ? "lbo" : "klbo") << ", signature " << s);
      REQUIRE(original[s].allFinite());
      CHECK(relative_difference(original[s], rigid[s]) < 1e-6);
      Eigen::MatrixXd back(n, original[s].cols());
      for (Eigen::Index i = 0; i < n; ++i) back.row(i) = permuted[s].row((i * 7919 + 13) % n);
      CHECK(relative_difference(original[s], back) < 1e-6);
    }
  }
}

TEST_CASE("signature grids follow the paper's intervals") {
  SpectralRange range{2.0, 800.0};
  const Eigen::VectorXd t = heat_kernel_times(range, 100);
  CHECK(t[0] == Approx(4.0 * std::log(10.0) / 800.0));
  CHECK(t[99] == Approx(4.0 * std::log(10.0) / 2.0));
  CHECK(std::log(t[1] / t[0]) == Approx(std::log(t[99] / t[98])));
  const Eigen::VectorXd e = wave_kernel_log_energies(range, 100);
  CHECK(e[0] == Approx(std::log(2.0)));
  CHECK(e[99] == Approx(std::log(800.0)));
  OperatorEigenbasis one;
  one.values = Eigen::VectorXd::Zero(3);
  one.zero_modes = 1;
  CHECK_THROWS_AS(spectral_range(one), NumericalError);
}
