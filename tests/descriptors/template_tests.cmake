# Template family (issue 8): normalisation, interpolation, decimation, bases, descriptors.
list(APPEND descriptor_test_files
  template_geometry_test.cpp
  template_descriptor_test.cpp
  template_pose_oblivious_feature_test.cpp
)
