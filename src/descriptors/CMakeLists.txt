# descriptors: the Descriptor interface, RunContext and FrameContext, one source per descriptor
# (or per family's shared part), the families and the registry.
target_sources(seqsim PRIVATE
  azimuth_rotation_search.cpp
  cdf_histogram.cpp
  cf_histogram.cpp
  d1_shape_distribution.cpp
  d2_shape_distribution.cpp
  descriptor.cpp
  df_histogram.cpp
  families.cpp
  family.cpp
  frame_context.cpp
  frame_volume.cpp
  fused_descriptor.cpp
  gaussian_mixture.cpp
  parameters.cpp
  pose_oblivious_values.cpp
  registry.cpp
  sampled_histogram.cpp
  shape_histogram.cpp
  shape_histogram_descriptor.cpp
  spectral_descriptors.cpp
  spectral_signatures.cpp
  spherical_harmonics.cpp
  spherical_histogram_rotation.cpp
  spin_image.cpp
  template_basis.cpp
  template_descriptors.cpp
  template_mapping.cpp
)

# The spherical binner keeps eight points in the lanes of one vector; a square root that may set
# errno would keep the compiler from vectorising it (no result changes: errno is never read).
set_source_files_properties(shape_histogram.cpp TARGET_DIRECTORY seqsim PROPERTIES COMPILE_OPTIONS -fno-math-errno)
