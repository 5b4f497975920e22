# The volume / spherical shape-histogram family, spin image and spherical harmonics (issue 4).
# OpenVDB is included by geometry/voxelization.cpp only (slow to compile); FFTW (pkg-config only
# on Debian) does the azimuthal rotation search.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
target_link_libraries(seqsim PRIVATE PkgConfig::FFTW3)
target_sources(seqsim PRIVATE
  geometry/voxelization.cpp
  descriptors/frame_volume.cpp
  descriptors/shape_histogram.cpp
  descriptors/azimuth_rotation_search.cpp
  descriptors/volume_shell_histogram.cpp
  descriptors/spherical_histogram_pca.cpp
  descriptors/spherical_histogram_rotation.cpp
  descriptors/spin_image.cpp
  descriptors/spherical_harmonics.cpp
)
