# Tests of the volume / spherical shape-histogram family, spin image and spherical harmonics (issue 4).
list(APPEND descriptor_test_files
  voxelization_test.cpp
  azimuth_rotation_search_test.cpp
  rotation_layouts_test.cpp
  spherical_histogram_test.cpp
  spin_image_test.cpp
  spherical_harmonics_test.cpp
)
