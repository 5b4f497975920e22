seqsim_module_tests(descriptors
  frame_context_test.cpp
  shape_distribution_test.cpp
  surface_shell_histogram_test.cpp
  registry_test.cpp
)
