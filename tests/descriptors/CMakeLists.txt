set(descriptor_test_files
  frame_context_test.cpp
  shape_distribution_test.cpp
  surface_shell_histogram_test.cpp
  registry_test.cpp
  conformance_test.cpp
)
# Descriptor families append their test files to descriptor_test_files here.
include(volume_histogram_tests.cmake OPTIONAL)
include(pose_oblivious_tests.cmake OPTIONAL)
include(spectral_tests.cmake OPTIONAL)
include(template_tests.cmake OPTIONAL)
seqsim_module_tests(descriptors ${descriptor_test_files})
