#pragma once
/// \file
/// Cotangent Laplace-Beltrami operator: the stiffness matrix W and the mixed Voronoi mass A of a
/// triangle mesh, made robust to what captured meshes contain, and the kinetic (curvature-weighted)
/// density of the KLBO.
///
/// Meyer, Desbrun, Schroeder, Barr, "Discrete differential-geometry operators for triangulated
/// 2-manifolds", VisMath 2002 (cotangent weights, mixed Voronoi areas); the curvature-based
/// spectral signatures paper (KLBO-IWKS), eqs. 4, 5 (operator), 16, 17, 22 (kinetic operator).
///
/// The generalised eigenproblem is W phi = lambda B phi with B = diag(mass) for the LBO and
/// B = diag(mass .* density) for the KLBO (see geometry/eigen_solver.hpp).

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

struct LaplacianOptions {
  /// Bound on |cot| of every angle used in a weight. A triangle whose cotangents would exceed it
  /// (a needle or a cap, down to zero area) gets its weights computed with its area raised to
  /// l_max^2 / (2 max_cotangent), l_max its longest edge. The element matrix stays the Gram
  /// matrix of its edge vectors over 4 x area, so W stays symmetric positive semidefinite with
  /// zero row sums (clamping cotangents one by one would not: it can make W indefinite).
  /// 1e4 bounds angles below about 0.006 degrees; a sane triangle is not touched.
  double max_cotangent = 1e4;
};

/// What the operator had to do with the mesh; counts, so that a run can report them per frame.
struct LaplacianReport {
  Eigen::Index vertices = 0;
  Eigen::Index faces = 0;
  /// Faces with a repeated corner or three coincident corners: no geometry, skipped.
  Eigen::Index collapsed_faces = 0;
  /// Faces whose area was raised to bound the cotangents (needles, caps, zero-area slivers).
  Eigen::Index regularized_faces = 0;
  /// Faces with an obtuse angle: Meyer's mixed area gives half the area to the obtuse corner.
  Eigen::Index obtuse_faces = 0;
  /// Edges of one face (a boundary): the operator has the natural (Neumann) condition there.
  Eigen::Index boundary_edges = 0;
  /// Edges of three or more faces: every face adds its cotangent term (the weak form sums them).
  Eigen::Index nonmanifold_edges = 0;
  /// Vertices in no used face: excluded from the operator (zero row, zero mass, inactive).
  Eigen::Index unreferenced_vertices = 0;
  /// Vertices whose faces all have zero area: given a mass floor of 1e-8 x the mean vertex mass,
  /// which only adds eigenvalues far above the low spectrum.
  Eigen::Index zero_mass_vertices = 0;
  /// Vertices of pieces of the weight graph with almost no area (below 1e-10 of the mass), held
  /// to the surface only by weights below 1e-8 of their faces' largest: a needle folded onto its
  /// own corner and dangling from the mesh by the third. Such a piece would be a spurious
  /// component with no stiffness to the rest, and W - sigma B numerically singular; its faces are
  /// dropped and its vertices excluded (zero row, zero mass, inactive). The faces' share of the
  /// mass of the vertices that stay (less than the piece's) is kept. A separate component with
  /// less than 1e-10 of the mass (a speck a millionth of the body's size) goes the same way.
  Eigen::Index detached_vertices = 0;
  /// Connected components of the active vertices: the operator has that many zero eigenvalues.
  Eigen::Index components = 0;
};

/// The discrete Laplace-Beltrami operator L = A^-1 W (paper eq. 4) as the symmetric pair (W, A).
struct CotanLaplacian {
  /// #V x #V stiffness, symmetric positive semidefinite, zero row sums:
  /// W_ij = -(cot alpha_ij + cot beta_ij) / 2 for an edge ij, W_ii = -sum_j W_ij. (Paper eq. 5
  /// writes the negative of this; the sign here makes the eigenvalues non-negative.)
  Eigen::SparseMatrix<double> W;
  /// #V mixed Voronoi areas (Meyer et al. 2002, figure 4), positive on active vertices; they sum
  /// to the area of the used faces. 0 on inactive vertices.
  Eigen::VectorXd mass;
  /// #V: 1 where the vertex belongs to the operator, 0 where excluded (unreferenced).
  Eigen::VectorXi active;
  /// #V connected component of each active vertex (0 .. components-1), -1 for inactive ones.
  Eigen::VectorXi component;
  LaplacianReport report;
};

/// The cotangent Laplacian of \p mesh.
/// \throw NumericalError when a face index is out of range, a used vertex has a non-finite
/// coordinate, or no face has positive area (the message says which).
CotanLaplacian cotan_laplacian(const TriangleSoup& mesh, const LaplacianOptions& options = {});

/// The KLBO kinetic density K_ii = max(epsilon, s H_i) (paper eq. 22), with H the mean curvature
/// (convex positive) and s = sqrt(area / 4 pi), the radius of the sphere of the same area. The
/// paper's normalisation term k (eq. 15) is left open; s makes K dimensionless, so epsilon means
/// the same at any scale and a round sphere has K = I (KLBO = LBO).
/// \param mean_curvature #V; \param area the surface area; \param epsilon paper: 1e-8.
Eigen::VectorXd kinetic_density(const Eigen::VectorXd& mean_curvature, double area, double epsilon = 1e-8);

}  // namespace seqsim
