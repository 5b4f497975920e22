# Template family (issue 8): frame normalisation, mean-value and Shepard interpolation, template
# decimation (geometry), feature functions and mappings, bases, the descriptors. Paths relative
# to src/; included by src/CMakeLists.txt. Uses the spectral family's Laplacian and eigen solver.
target_sources(seqsim PRIVATE
  geometry/frame_normalization.cpp
  geometry/mean_value_coordinates.cpp
  geometry/shepard_interpolation.cpp
  geometry/decimation.cpp
  descriptors/template_mapping.cpp
  descriptors/template_basis.cpp
  descriptors/template_descriptors.cpp
)
# OpenMesh's Decimater (ModQuadric) for templates given as large meshes.
target_link_libraries(seqsim PRIVATE OpenMeshTools)
