seqsim_module_tests(pipeline
  run_test.cpp
)
