# geometry: the triangle soup and what is computed on it (sampling, primitives, voxelization,
# the ray scene, shape diameter, geodesic graph and centricity, Laplacian, curvature, the eigen
# solver and its Lanczos iteration, normalisation, interpolation, decimation). vertex_kdtree.hpp
# is private: it includes nanoflann, a private dependency.
target_sources(seqsim PRIVATE
  centricity.cpp
  curvature.cpp
  decimation.cpp
  eigen_solver.cpp
  frame_normalization.cpp
  geodesic_graph.cpp
  lanczos.cpp
  laplacian.cpp
  mean_value_coordinates.cpp
  mesh_repair.cpp
  primitives.cpp
  ray_scene.cpp
  shape_diameter.cpp
  shepard_interpolation.cpp
  signed_volume.cpp
  surface_sampler.cpp
  triangle_soup.cpp
  vertex_kdtree.hpp
  voxelization.cpp
)

# Shepard interpolation sums eight points at once in vector lanes and must give the one-point
# loop's bits; without contraction both are the same IEEE operations whatever the build flags.
set_source_files_properties(shepard_interpolation.cpp TARGET_DIRECTORY seqsim PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
