#pragma once
/// \file
/// Polygonising an implicit surface through an OpenVDB narrow-band level set. This pair is the
/// only place in the sequences module that includes OpenVDB (its headers cost ~30 s to compile).

#include <Eigen/Geometry>
#include <functional>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// Signed distance to a surface, negative inside. Must be 1-Lipschitz (exact or an
/// under-estimate far from the surface) and safe to call from several threads at once.
using SignedDistanceFunction = std::function<double(const Eigen::Vector3d&)>;

struct LevelSetMeshingParameters {
  /// Voxel edge length in world units; the vertex count grows as area / voxel_size^2.
  double voxel_size = 0.01;
  /// OpenVDB volumeToMesh adaptivity in [0, 1]: 0 gives the uniform dual mesh, larger values
  /// merge voxels where the surface is flat.
  double adaptivity = 0.0;
  /// Offset of the voxel lattice in voxels (each component in [0, 1)): the same surface
  /// sampled by a shifted grid, a different but equally valid mesh.
  Eigen::Vector3d grid_shift = Eigen::Vector3d::Zero();
};

/// Triangles of the zero level set of \p sdf within \p bounds (which must contain the whole
/// surface), oriented counter-clockwise seen from outside; quads are split along their shorter
/// diagonal and polygons with a repeated corner dropped. The vertex list may hold points no
/// triangle uses. The function is sampled in a 3-voxel narrow band only; the result does not
/// depend on the thread count.
/// \throw OptionError for a non-positive voxel size, adaptivity outside [0, 1] or empty bounds.
TriangleSoup mesh_level_set(const SignedDistanceFunction& sdf, const Eigen::AlignedBox3d& bounds,
                            const LevelSetMeshingParameters& parameters);

}  // namespace seqsim
