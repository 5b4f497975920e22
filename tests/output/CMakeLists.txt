seqsim_module_tests(output
  animation_export_test.cpp
)
