#pragma once
/// \file
/// The common currency of seqsim: a triangle mesh as two Eigen matrices.

#include <Eigen/Core>
#include <cstddef>

namespace seqsim {

/// #V by 3 vertex positions, row-major so a row is one contiguous point.
using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #F by 3 zero-based vertex indices of triangles.
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A triangle mesh without connectivity structures; topology-dependent code builds its own.
struct TriangleSoup {
  Vertices V;
  Faces F;
};

/// #F areas of the triangles.
Eigen::VectorXd face_areas(const TriangleSoup& mesh);

/// Centre of mass of the surface (area-weighted triangle centroids); \pre positive total area.
Eigen::Vector3d surface_centroid(const TriangleSoup& mesh, const Eigen::VectorXd& areas);

/// Side lengths of the axis-aligned bounding box of the vertices (zero for an empty mesh).
Eigen::Vector3d bounding_box_extent(const TriangleSoup& mesh);

/// Twice the largest distance of a vertex from the surface centroid: a length that, unlike the
/// bounding box, does not change under rotation. seqsim's run-level length unit (see
/// descriptors/frame_context.hpp). \pre positive total area.
double centroid_ball_diameter(const TriangleSoup& mesh);

/// Undirected edges that exactly one face uses: 0 for a closed (watertight) surface.
std::size_t count_boundary_edges(const Faces& F);

/// A copy with every vertex mapped by p -> scale * R p + t.
TriangleSoup transformed(const TriangleSoup& mesh, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                         double scale = 1.0);

}  // namespace seqsim
