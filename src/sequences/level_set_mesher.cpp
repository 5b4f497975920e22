#include "seqsim/sequences/level_set_mesher.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <mutex>
#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/signed_volume.hpp"

namespace seqsim {
namespace {

std::once_flag openvdb_initialised;

/// Sampled blocks match OpenVDB's 8^3 leaf nodes, so a block fills exactly one leaf.
constexpr int block_size = 8;
/// Half-width of the narrow band in voxels: volumeToMesh needs a few voxels either side.
constexpr double band_voxels = 3.0;

}  // namespace

TriangleSoup mesh_level_set(const SignedDistanceFunction& sdf, const Eigen::AlignedBox3d& bounds,
                            const LevelSetMeshingParameters& parameters) {
  const double h = parameters.voxel_size;
  if (!(h > 0.0) || !std::isfinite(h)) throw OptionError("level set voxel size must be positive");
  if (!(parameters.adaptivity >= 0.0 && parameters.adaptivity <= 1.0))
    throw OptionError("level set adaptivity must be in [0, 1]");
  if (bounds.isEmpty()) throw OptionError("level set bounds are empty");
  std::call_once(openvdb_initialised, [] { openvdb::initialize(); });

  // Voxel (i, j, k) sits at origin + h (i, j, k); the padding keeps the band inside the lattice.
  const double padding = (band_voxels + 2.0) * h;
  const Eigen::Vector3d origin =
      bounds.min() - Eigen::Vector3d::Constant(padding) + parameters.grid_shift.cwiseMax(0.0).cwiseMin(1.0) * h;
  const Eigen::Vector3d extent = bounds.max() + Eigen::Vector3d::Constant(padding) - origin;
  std::array<int, 3> blocks{};
  for (int axis = 0; axis < 3; ++axis)
    blocks[axis] = static_cast<int>(std::ceil(extent[axis] / (h * block_size))) + 1;

  // Pass 1: blocks that can hold band voxels. The field is 1-Lipschitz, so a block whose centre
  // lies farther from the surface than its half-diagonal plus the band width holds none.
  const double block_half_diagonal = 0.5 * std::sqrt(3.0) * (block_size - 1) * h;
  const std::size_t block_count = static_cast<std::size_t>(blocks[0]) * blocks[1] * blocks[2];
  const auto block_coordinates = [&](std::size_t index) {
    return std::array<int, 3>{static_cast<int>(index % blocks[0]), static_cast<int>(index / blocks[0] % blocks[1]),
                              static_cast<int>(index / blocks[0] / blocks[1])};
  };
  const auto voxel_position = [&](int i, int j, int k) {
    return Eigen::Vector3d(origin.x() + h * i, origin.y() + h * j, origin.z() + h * k);
  };
  std::vector<char> near_surface(block_count, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, block_count), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t index = r.begin(); index != r.end(); ++index) {
      const auto b = block_coordinates(index);
      const double centre_offset = 0.5 * (block_size - 1);
      const Eigen::Vector3d centre = origin + h * (Eigen::Vector3d(b[0], b[1], b[2]) * block_size +
                                                   Eigen::Vector3d::Constant(centre_offset));
      near_surface[index] = std::abs(sdf(centre)) <= block_half_diagonal + band_voxels * h;
    }
  });
  std::vector<std::size_t> sampled_blocks;
  for (std::size_t index = 0; index < block_count; ++index)
    if (near_surface[index]) sampled_blocks.push_back(index);

  // Pass 2: sample every voxel of those blocks in parallel, each block into its own slot.
  constexpr int voxels_per_block = block_size * block_size * block_size;
  std::vector<float> samples(sampled_blocks.size() * voxels_per_block);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sampled_blocks.size()),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t s = r.begin(); s != r.end(); ++s) {
                        const auto b = block_coordinates(sampled_blocks[s]);
                        float* out = &samples[s * voxels_per_block];
                        for (int i = 0; i < block_size; ++i)
                          for (int j = 0; j < block_size; ++j)
                            for (int k = 0; k < block_size; ++k)
                              *out++ = static_cast<float>(sdf(voxel_position(
                                  b[0] * block_size + i, b[1] * block_size + j, b[2] * block_size + k)));
                      }
                    });

  // Pass 3: the narrow band as active voxels; the flood fill gives the rest inside/outside signs.
  const float background = static_cast<float>(band_voxels * h);
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(background);
  openvdb::math::Transform::Ptr transform = openvdb::math::Transform::createLinearTransform(h);
  transform->postTranslate(openvdb::Vec3d(origin.x(), origin.y(), origin.z()));
  grid->setTransform(transform);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  {
    openvdb::FloatGrid::Accessor accessor = grid->getAccessor();
    for (std::size_t s = 0; s < sampled_blocks.size(); ++s) {
      const auto b = block_coordinates(sampled_blocks[s]);
      const float* in = &samples[s * voxels_per_block];
      for (int i = 0; i < block_size; ++i)
        for (int j = 0; j < block_size; ++j)
          for (int k = 0; k < block_size; ++k, ++in)
            if (std::abs(*in) < background)
              accessor.setValue(openvdb::Coord(b[0] * block_size + i, b[1] * block_size + j, b[2] * block_size + k),
                                *in);
    }
  }
  openvdb::tools::signedFloodFill(grid->tree());

  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.0, parameters.adaptivity, true);

  TriangleSoup mesh;
  mesh.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int axis = 0; axis < 3; ++axis) mesh.V(static_cast<Eigen::Index>(i), axis) = points[i][axis];
  std::vector<std::array<int, 3>> faces;
  faces.reserve(triangles.size() + 2 * quads.size());
  const auto add_triangle = [&](openvdb::Index a, openvdb::Index b, openvdb::Index c) {
    if (a != b && b != c && c != a) faces.push_back({static_cast<int>(a), static_cast<int>(b), static_cast<int>(c)});
  };
  for (const openvdb::Vec3I& t : triangles) add_triangle(t[0], t[1], t[2]);
  for (const openvdb::Vec4I& q : quads) {
    // The shorter diagonal gives the better-shaped pair of triangles.
    const double diagonal_02 = (points[q[0]] - points[q[2]]).lengthSqr();
    const double diagonal_13 = (points[q[1]] - points[q[3]]).lengthSqr();
    if (diagonal_02 <= diagonal_13) {
      add_triangle(q[0], q[1], q[2]);
      add_triangle(q[0], q[2], q[3]);
    } else {
      add_triangle(q[0], q[1], q[3]);
      add_triangle(q[1], q[2], q[3]);
    }
  }
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int corner = 0; corner < 3; ++corner) mesh.F(static_cast<Eigen::Index>(f), corner) = faces[f][corner];

  // OpenVDB's winding convention is not documented; make the result outward by its volume.
  if (signed_volume(mesh) < 0.0) mesh.F.col(1).swap(mesh.F.col(2));
  return mesh;
}

}  // namespace seqsim
